/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM
-------------------------------------------------------------------------------
    Copyright (C) 2011-2017 OpenFOAM Foundation (interFoam, which this is)
    Copyright (C) 2026 The foampile authors (the coupling for stiff grains)
-------------------------------------------------------------------------------
License
    This file is part of foampile (SPDX-License-Identifier:
    GPL-3.0-or-later), derived from OpenFOAM's interFoam (v1912).

    foampile is free software: you can redistribute it and/or modify it
    under the terms of the GNU General Public License as published by
    the Free Software Foundation, either version 3 of the License, or
    (at your option) any later version.

    foampile is distributed in the hope that it will be useful, but WITHOUT
    ANY WARRANTY; without even the implied warranty of MERCHANTABILITY or
    FITNESS FOR A PARTICULAR PURPOSE.  See the GNU General Public License
    for more details.

    You should have received a copy of the GNU General Public License
    along with foampile.  If not, see <https://www.gnu.org/licenses/>.

Application
    granularInterFoam

Description
    interFoam (OpenFOAM v1912) for a granular phase some 10^5 times more
    viscous than the air around it.

    Based on interFoam: the same two incompressible, immiscible phases, the
    same VOF phase fraction advected by MULES with interface compression
    (VoF/alphaEqn.H, unchanged), the same mixture, viscosity models, function
    objects and fvOptions, and, with "coupling PISO" (the default),
    interFoam's own UEqn.H and pEqn.H: the same answer to the last digit.
    What differs with "coupling granular":

    - The pressure-velocity coupling (UEqnGranular.H, pEqnGranular.H).
      interFoam's PISO correctors build the pressure equation on 1/diag(A);
      where the viscous number D = nu dt/dx^2 is in the hundreds, that
      under-estimates the velocity's answer to a pressure gradient by about
      D, and the corrector loop needs a number of correctors that grows like
      1/dx. Here the momentum equation is assembled once per outer corrector
      and each corrector solves it implicitly at the latest pressure, then
      solves one pressure equation on the SIMPLEC coefficient 1/(A - H1)
      (the velocity's answer to a smooth pressure change) and adds the
      viscous part of the pressure's answer for the rough one (the
      rotational pressure correction), at half its Jacobi estimate: the
      roughest (checkerboard) mode's viscous answer is twice the estimate's
      diagonal, so the whole of it would reverse that mode's error instead of
      removing it, and at caps of 10^2-10^4 m^2/s, near walls and the axis,
      it grew (docs/model.md). Each corrector cuts the pressure residual
      about threefold whatever D is, and repeated they converge to
      interFoam's converged PISO answer.
    - The correctors start from the pressure extrapolated in time
      ("extrapolatePressure"), so that what they converge is of second order
      in the step.
    - With "CourantCells grains" the Courant number that sets the step is
      the grains' (cells with alpha >= 0.5), not the air's, which squirts
      out ahead of a front at two to three times its speed; the interface
      keeps its own limit, maxAlphaCo, and every cell a looser one,
      maxCoAllCells, so that the air, which the momentum equation convects
      with the last step's flux, cannot run away.
    - With "maxStepOvershoot" (off by default) the last pressure solve of a
      step goes on, ten times tighter, until the divergence its flux leaves
      in the cells of grains, dt max(-div phi, 0), the grain fraction's rise
      above 1 in a full cell the next step, is within it (pEqnGranular.H).
    - A static mesh (fvMesh, not dynamicFvMesh): the scenes are fixed boxes.
    - A per-step profile in the log ("Profile:" lines: CPU seconds of the
      phase fraction, the viscosity, the momentum equation, the pressure
      equation's assembly and its linear solves), read by foampile's
      benchmarks; with "reportPeak yes", where the grains are fastest.

Usage
    In system/fvSolution (couplingControls.H lists every entry and its
    range; foampile's scene keys of the same names write them):
    \verbatim
    PIMPLE
    {
        momentumPredictor   yes;        // granular needs it
        nOuterCorrectors    1;
        coupling            granular;   // PISO (interFoam's, default) | granular
        nCorrectors         2;          // momentum + pressure solves per step
        viscousPressure     0.5;        // factor on the rotational correction
        consistentFloor     0.5;        // 1/(A - H1) >= this x rho/dt
        extrapolatePressure yes;
        CourantCells        grains;     // all (interFoam's, default) | grains
        maxCoAllCells       1;          // and every cell below this
        maxStepOvershoot    0;          // > 0: the last pressure solve
                                        // tightened until its flux's rise
                                        // dt max(-div phi, 0) is below it
    }
    \endverbatim

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "CMULES.H"
#include "EulerDdtScheme.H"
#include "localEulerDdtScheme.H"
#include "CrankNicolsonDdtScheme.H"
#include "subCycle.H"
#include "immiscibleIncompressibleTwoPhaseMixture.H"
#include "turbulentTransportModel.H"
#include "pimpleControl.H"
#include "fvOptions.H"
#include "CorrectPhi.H"
#include "fvcSmooth.H"
#include "couplingControls.H"
#include "cachedReconstruct.H"
#include "laplacianDiagonal.H"
#include "stepProfile.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "interFoam for a granular phase much more viscous than the other:"
        " VOF with MULES, and a pressure-velocity coupling that converges"
        " in one or two pressure solves per step."
    );

    #include "postProcess.H"

    #include "addCheckCaseOptions.H"
    #include "setRootCaseLists.H"
    #include "createTime.H"
    #include "createMesh.H"
    #include "initContinuityErrs.H"
    #include "createControl.H"
    #include "createTimeControls.H"
    // interFoam's pEqn.H and initCorrectPhi.H ask whether the flux is to be
    // corrected after the mesh moved: never, on a static mesh.
    const bool correctPhi = false;
    #include "createFields.H"
    #include "createAlphaFluxes.H"
    #include "initCorrectPhi.H"
    #include "createUfIfPresent.H"

    turbulence->validate();

    foampile::couplingControls coupling(pimple);
    if (coupling.extrapolatePressure())
    {
        // Two old levels of the pressure, kept from here on.
        p_rgh.oldTime().oldTime();
    }

    if (!LTS)
    {
        #include "grainsCourantNo.H"
        #include "setInitialDeltaT.H"
    }

    foampile::stepProfile profile;
    const foampile::cachedReconstruct reconstructor(mesh);

    // * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //
    Info<< "\nStarting time loop\n" << endl;

    while (runTime.run())
    {
        #include "readTimeControls.H"
        coupling.read();

        if (LTS)
        {
            #include "setRDeltaT.H"
        }
        else
        {
            #include "grainsCourantNo.H"
            #include "alphaCourantNo.H"
            #include "setDeltaT.H"
        }

        ++runTime;

        Info<< "Time = " << runTime.timeName() << nl << endl;

        profile.start();

        if
        (
            coupling.granular() && coupling.extrapolatePressure()
         && runTime.timeIndex() > runTime.startTimeIndex() + 1
        )
        {
            // The correctors start from the pressure extrapolated in time:
            // what is left for them to converge is then of second order in
            // the step, not of first.
            const scalar ratio =
                runTime.deltaTValue()/runTime.deltaT0Value();
            p_rgh.storeOldTimes();
            // The internal field, then the patches from it: the walls'
            // fixedFluxPressure keeps the gradient the last pressure equation
            // set (constrainPressure sets it anew in each corrector), and a
            // processor patch must hold its neighbour's extrapolated value, or
            // the first corrector's pressure gradient is wrong across the cut
            // (a deposit on two ranks crept there and never came to rest).
            p_rgh.primitiveFieldRef() = p_rgh.oldTime().primitiveField()
              + ratio
               *(
                    p_rgh.oldTime().primitiveField()
                  - p_rgh.oldTime().oldTime().primitiveField()
                );
            // (Only the coupled patches: fixedFluxPressure may not be
            // evaluated before constrainPressure has set its gradient.)
            volScalarField::Boundary& p_rghB = p_rgh.boundaryFieldRef();
            const label nRequests = Pstream::nRequests();
            forAll(p_rghB, patchi)
            {
                if (p_rghB[patchi].coupled())
                {
                    p_rghB[patchi].initEvaluate(Pstream::defaultCommsType);
                }
            }
            if
            (
                Pstream::parRun()
             && Pstream::defaultCommsType == Pstream::commsTypes::nonBlocking
            )
            {
                Pstream::waitRequests(nRequests);
            }
            forAll(p_rghB, patchi)
            {
                if (p_rghB[patchi].coupled())
                {
                    p_rghB[patchi].evaluate(Pstream::defaultCommsType);
                }
            }
        }

        // --- Pressure-velocity PIMPLE corrector loop
        while (pimple.loop())
        {
            #include "alphaControls.H"
            #include "alphaEqnSubCycle.H"
            profile.lap(profile.alpha);

            mixture.correct();
            profile.lap(profile.viscosity);

            if (pimple.frozenFlow())
            {
                continue;
            }

            if (coupling.granular())
            {
                // The momentum equation assembled once, then correctors of
                // one implicit momentum solve and one pressure equation each,
                // with the phase fraction and the viscosity of this outer
                // corrector held (pEqnGranular.H).
                #include "UEqnGranular.H"
                profile.lap(profile.momentum);

                while (pimple.correct())
                {
                    #include "pEqnGranular.H"
                }
            }
            else
            {
                #include "UEqn.H"
                profile.lap(profile.momentum);

                // --- Pressure corrector loop
                while (pimple.correct())
                {
                    #include "pEqn.H"
                }
                profile.lap(profile.pressure);
            }

            if (pimple.turbCorr())
            {
                turbulence->correct();
            }
        }

        if (coupling.reportPeak())
        {
            #include "reportPeak.H"
        }

        runTime.write();
        profile.lap(profile.other);
        profile.report(Info);

        runTime.printExecutionTime(Info);
    }

    Info<< "End\n" << endl;

    return 0;
}


// ************************************************************************* //
