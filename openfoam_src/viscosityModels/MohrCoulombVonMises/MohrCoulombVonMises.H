/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM

Class
    Foam::viscosityModels::MohrCoulombVonMises

Description
    Pressure- and strain-rate-dependent viscosity of a granular phase: the
    von Mises plasticity potential with a Mohr-Coulomb yield surface, as in
    the seed paper (its Eqs. 1, 2 and 5, with p where the paper's Eq. 5
    misprints rho). Its friction coefficient is constant,

        mu = sin(phi),     eta = p sin(phi) / (2 sqrt(I2)) = mu p / gammaDot

    and with the paper's regularisation (the default)

        eta = alpha + p sin(phi) / (2 sqrt(beta + I2))
        I2  = 0.5 (u_x^2 + v_y^2) + 0.25 (u_y + v_x)^2 = strainRate()^2 / 4

    The regularisations, the pressure floor pMin and the cap nuMax are those
    of granularViscosity.

Usage
    In constant/transportProperties, in the grains' phase dictionary:
    \verbatim
    grains
    {
        transportModel  MohrCoulombVonMises;
        rho             2600;
        MohrCoulombVonMisesCoeffs
        {
            frictionAngle   34;     // [deg]
            regularisation  paper;  // paper | cap | exponential (optional)
            alpha           1;      // [Pa s]   paper: viscosity floor
            beta            0.075;  // [1/s^2]  paper: strain-rate regularisation
            gammaDot0       0.5;    // [1/s]    exponential: strain-rate scale
            pMin            0;      // [Pa]     pressure floor
            nuMax           2;      // [m^2/s]  kinematic viscosity cap
            p               p;      // name of the pressure field (optional)
        }
    }
    \endverbatim

SourceFiles
    MohrCoulombVonMises.C

\*---------------------------------------------------------------------------*/

#ifndef MohrCoulombVonMises_H
#define MohrCoulombVonMises_H

#include "granularViscosity.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace viscosityModels
{

/*---------------------------------------------------------------------------*\
                     Class MohrCoulombVonMises Declaration
\*---------------------------------------------------------------------------*/

class MohrCoulombVonMises
:
    public granularViscosity
{
    // Private data

        //- Internal friction angle [deg]
        scalar frictionAngle_;


protected:

    // Protected Member Functions

        //- Read the friction angle
        virtual void readFrictionCoeffs();

        //- sin(phi), whatever the shear rate and pressure
        virtual tmp<volScalarField> frictionCoefficient
        (
            const volScalarField& gammaDot,
            const volScalarField& p
        ) const;


public:

    //- Runtime type information
    TypeName("MohrCoulombVonMises");


    // Constructors

        //- Construct from components
        MohrCoulombVonMises
        (
            const word& name,
            const dictionary& viscosityProperties,
            const volVectorField& U,
            const surfaceScalarField& phi
        );


    //- Destructor
    virtual ~MohrCoulombVonMises() = default;
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace viscosityModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
