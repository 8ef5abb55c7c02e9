// One corrector of "coupling granular": the momentum equation solved at the
// latest pressure, then one pressure equation (granularInterFoam.C says why;
// docs/model.md has the derivation and the measurements).
//
// interFoam's pEqn.H corrects the velocity by rAU = 1/A, the inverse of the
// momentum matrix's diagonal. In the grains A is mostly viscous, rho/dt times
// (1 + 4D) with D = nu dt/dx^2 of 100-500, while a smooth change of pressure
// moves the grains as if they had only their inertia, rho/dt: the neighbours'
// viscous coefficients (H1) move with the cell and cancel the diagonal's. So
// the pressure equation here is built on rAtU = 1/(A - H1) (SIMPLEC, as
// pimpleFoam's "consistent"), with the last pressure's force carried by the
// momentum predictor's velocity, and the pressure increment gets the viscous
// part of the coupled answer for the changes too rough for the neighbours to
// follow (the rotational pressure correction, -mu div(U*) in a uniform
// fluid). Repeated, the correctors converge to interFoam's converged PISO
// answer; each reduces the pressure residual about threefold, whatever D is.
{
    // The pressure's force at the start of this corrector, on the faces.
    const surfaceScalarField snGradp0("snGradp0", fvc::snGrad(p_rgh)*mesh.magSf());
    const volVectorField predictorForce(reconstructor(forceFlux - snGradp0));

    // The last corrector's solve to UFinal's tolerance, the others to U's:
    // the next corrector starts from this velocity, so an early solve need
    // not go further than the pressure it was solved at is right.
    solve
    (
        UEqn == predictorForce,
        mesh.solver
        (
            U.select(pimple.finalIter() && pimple.corrPISO() >= pimple.nCorrPISO())
        )
    );
    fvOptions.correct(U);
    profile.lap(profile.momentumSolve);

    volScalarField rAU("rAU", 1.0/UEqn.A());
    surfaceScalarField rAUf("rAUf", fvc::interpolate(rAU));

    // pimpleFoam floors 1/(A - H1) at 0.1 A, which would keep rAtU within
    // 10 rAU and leave most of the D-fold under-estimate in place; the floor
    // here is on the inertia, which A - H1 exceeds unless the convective
    // part makes it smaller.
    const volScalarField rAtU
    (
        "rAtU",
        1.0
       /max
        (
            1.0/rAU - UEqn.H1(),
            coupling.consistentFloor()*rho/runTime.deltaT()
        )
    );
    const surfaceScalarField rAtUf("rAtUf", fvc::interpolate(rAtU));

    const volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p_rgh));

    // The predictor's flux (interFoam's with the last pressure): its
    // divergence is the rotational correction's div(U*).
    surfaceScalarField phiHbyA
    (
        "phiHbyA",
        fvc::flux(HbyA)
      + MRF.zeroFilter(fvc::interpolate(rho*rAU)*fvc::ddtCorr(U, phi, Uf))
      + rAUf*(forceFlux - snGradp0)
    );
    MRF.makeRelative(phiHbyA);

    if (p_rgh.needReference())
    {
        fvc::makeRelative(phiHbyA, U);
        adjustPhi(phiHbyA, U, p_rgh);
        fvc::makeAbsolute(phiHbyA, U);
    }

    const volScalarField divUstar("divUstar", fvc::div(phiHbyA));

    // The last pressure's force moved onto the rAtU coefficient: the equation
    // below then solves for the pressure on rAtU. Gravity and surface tension
    // stay on rAU with the predictor's velocity, so a layer at rest in
    // hydrostatic balance stays so.
    phiHbyA += rAtUf*snGradp0;

    // Update the pressure BCs to ensure flux consistency
    constrainPressure(p_rgh, U, phiHbyA, rAtUf, MRF);

    scalarField diagAt;
    profile.lap(profile.pressure);

    while (pimple.correctNonOrthogonal())
    {
        fvScalarMatrix p_rghEqn
        (
            fvm::laplacian(rAtUf, p_rgh) == fvc::div(phiHbyA)
        );

        p_rghEqn.setReference(pRefCell, getRefCellValue(p_rgh, pRefCell));
        diagAt = -p_rghEqn.D();

        p_rghEqn.solve(mesh.solver(p_rgh.select(pimple.finalInnerIter())));

        if (pimple.finalInnerIter() && coupling.maxStepOvershoot() > 0)
        {
            // What the last solve leaves of the flux's divergence, the next
            // phase-fraction step turns into alpha > 1 where the flux converges
            // on a full cell, by about dt (-div phi) (docs/model.md, "The grain
            // fraction's bound"); where the grains are at rest it is a spurious
            // velocity. So the solve goes on, ten times tighter each time, until
            // that is within the bound in every cell of grains, rather than
            // stopping at a normalised residual that is too tight for one scene
            // and too loose for another. Over the cells of grains (alpha >= 0.5,
            // as the grains' Courant number), not the full ones alone: counted
            // over those, a deposit at rest in a 3D slot flickered back to
            // 0.1 m/s (docs/model.md).
            const scalar grainsCell = 0.5;
            dictionary tighter(mesh.solver(p_rgh.select(true)));
            scalar tolerance = tighter.get<scalar>("tolerance");
            for (label attempt = 0; ; ++attempt)
            {
                const scalarField converging
                (
                    max(-fvc::div(phiHbyA - p_rghEqn.flux())().primitiveField(), scalar(0))
                   *pos0(alpha1.primitiveField() - grainsCell)
                );
                const scalar overshoot = runTime.deltaTValue()*gMax(converging);
                const bool within = overshoot <= coupling.maxStepOvershoot();
                if (within || attempt == 3)
                {
                    // (The next step's dt, which the rise goes with, may be
                    // somewhat larger than this one's: the bound is an estimate.)
                    Info<< "Step overshoot: " << overshoot
                        << " (last pressure solve to " << tolerance << ")"
                        << (within ? "" : ", above the bound") << endl;
                    break;
                }
                tolerance /= 10;
                tighter.set("tolerance", tolerance);
                tighter.set("relTol", 0);
                p_rghEqn.solve(tighter);
            }
        }
        profile.lap(profile.pressureSolve);

        if (pimple.finalNonOrthogonalIter())
        {
            phi = phiHbyA - p_rghEqn.flux();

            U = HbyA + rAU*predictorForce
              - rAtU*reconstructor(fvc::snGrad(p_rgh)*mesh.magSf() - snGradp0);
            U.correctBoundaryConditions();
            fvOptions.correct(U);
        }
    }

    if (coupling.viscousPressure() > 0)
    {
        // The viscous part of the pressure's answer, mu div(U*) in a uniform
        // fluid, times viscousPressure (0.5: a Jacobi estimate, which the
        // checkerboard's viscous answer, twice its diagonal, would overshoot
        // by a factor of 2 at the factor 1), from the two pressure matrices'
        // diagonals: a cell's pressure
        // moves its faces' fluxes by rAUf (the viscous answer, right for a
        // change local to the cell) against rAtUf (the inertial one). The
        // difference of their inverses is mu in the bulk and falls to nothing
        // where a face opens to the air, whose answer both share (a pile's
        // corner, the free surface): there the cell's own mu would overshoot
        // and the correctors diverge.
        const scalarField diagA(foampile::laplacianDiagonal(rAUf, p_rgh));
        const scalarField& V = mesh.V();

        const scalarField muViscous
        (
            max(V/max(diagA, VSMALL) - V/max(diagAt, VSMALL), scalar(0))
        );

        p_rgh.primitiveFieldRef() -=
            coupling.viscousPressure()*muViscous*divUstar.primitiveField();
        p_rgh.correctBoundaryConditions();
    }

    #include "continuityErrs.H"

    // Correct Uf if the mesh is moving
    fvc::correctUf(Uf, U, phi);

    // Make the fluxes relative to the mesh motion
    fvc::makeRelative(phi, U);

    p == p_rgh + rho*gh;

    if (p_rgh.needReference())
    {
        p += dimensionedScalar
        (
            "p",
            p.dimensions(),
            pRefValue - getRefCellValue(p, pRefCell)
        );
        p_rgh = p - rho*gh;
    }
    profile.lap(profile.pressure);
}
