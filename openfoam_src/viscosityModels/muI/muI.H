/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM

Class
    Foam::viscosityModels::muI

Description
    The mu(I) rheology of dense granular flows (Jop, Forterre & Pouliquen
    2006, Nature 441): the friction coefficient grows with the inertial
    number I from its static value mus to a limit mu2,

        mu(I) = mus + (mu2 - mus) / (1 + I0/I),   I = gammaDot d / sqrt(p/rho)
        eta   = mu(I) p / gammaDot

    with d the grain diameter and rho the phase's density. It is evaluated as

        mu = mus + (mu2 - mus) gammaDot d sqrt(rho)
                 / (gammaDot d sqrt(rho) + I0 sqrt(p))

    which is the same for p > 0 and tends to mu2 (not 0/0) where the pressure
    vanishes at a free surface. I uses the true shear rate whatever the
    regularisation; the regularisations, the pressure floor pMin (which also
    enters I) and the cap nuMax are those of granularViscosity.

    Parameters: glass beads mus = tan(20.9 deg), mu2 = tan(32.76 deg),
    I0 = 0.279 (Jop et al. 2006); Lagree, Staron & Popinet 2011 use
    mus = 0.32, mu2 = 0.60, I0 = 0.4.

Usage
    In constant/transportProperties, in the grains' phase dictionary:
    \verbatim
    grains
    {
        transportModel  muI;
        rho             2600;
        muICoeffs
        {
            mus             0.382;  // static friction coefficient
            mu2             0.644;  // limiting friction coefficient
            I0              0.279;  // inertial number scale
            d               0.001;  // [m] grain diameter
            regularisation  cap;    // paper | cap | exponential (optional)
            pMin            0;      // [Pa]     pressure floor
            nuMax           2;      // [m^2/s]  kinematic viscosity cap
            p               p;      // name of the pressure field (optional)
        }
    }
    \endverbatim

SourceFiles
    muI.C

\*---------------------------------------------------------------------------*/

#ifndef muI_H
#define muI_H

#include "granularViscosity.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace viscosityModels
{

/*---------------------------------------------------------------------------*\
                              Class muI Declaration
\*---------------------------------------------------------------------------*/

class muI
:
    public granularViscosity
{
    // Private data

        //- Static friction coefficient
        scalar mus_;

        //- Limiting friction coefficient at large I
        scalar mu2_;

        //- Inertial number scale
        scalar I0_;

        //- Grain diameter [m]
        dimensionedScalar d_;


protected:

    // Protected Member Functions

        //- Read mus, mu2, I0 and d
        virtual void readFrictionCoeffs();

        //- mu(I) at the given shear rate and (floored) pressure
        virtual tmp<volScalarField> frictionCoefficient
        (
            const volScalarField& gammaDot,
            const volScalarField& p
        ) const;


public:

    //- Runtime type information
    TypeName("muI");


    // Constructors

        //- Construct from components
        muI
        (
            const word& name,
            const dictionary& viscosityProperties,
            const volVectorField& U,
            const surfaceScalarField& phi
        );


    //- Destructor
    virtual ~muI() = default;
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace viscosityModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
