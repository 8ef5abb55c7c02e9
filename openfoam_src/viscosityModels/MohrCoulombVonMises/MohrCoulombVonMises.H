/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM

Class
    Foam::viscosityModels::MohrCoulombVonMises

Description
    Pressure- and strain-rate-dependent viscosity of a granular phase: the
    von Mises plasticity potential with a Mohr-Coulomb yield surface,
    regularised as in the seed paper (its Eqs. 1, 2 and 5, with p where the
    paper's Eq. 5 misprints rho):

        eta = alpha + p sin(phi) / (2 sqrt(beta + I2))
        I2  = 0.5 (u_x^2 + v_y^2) + 0.25 (u_y + v_x)^2 = strainRate()^2 / 4

    p is the full pressure (p_rgh + rho g h, Pa), floored at pMin because the
    yield stress of a granular medium vanishes, and must not turn negative,
    where the pressure does. The kinematic viscosity eta/rho is capped at
    nuMax, which bounds the stiffness of the momentum equation.

    The density is the phase's own "rho" entry, so the law is written once
    in terms of the dynamic viscosity, as the paper states it.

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
            alpha           1;      // [Pa s]   viscosity floor
            beta            0.075;  // [1/s^2]  strain-rate regularisation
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

#include "viscosityModel.H"
#include "dimensionedScalar.H"
#include "volFields.H"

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
    public viscosityModel
{
    // Private data

        dictionary MohrCoulombVonMisesCoeffs_;

        //- Internal friction angle [deg]
        scalar frictionAngle_;

        //- Viscosity floor [Pa s]
        dimensionedScalar alpha_;

        //- Regularisation of the strain-rate invariant [1/s^2]
        dimensionedScalar beta_;

        //- Pressure floor [Pa]
        dimensionedScalar pMin_;

        //- Kinematic viscosity cap [m^2/s]
        dimensionedScalar nuMax_;

        //- Density of the phase [kg/m^3], read from the phase dictionary
        dimensionedScalar rho_;

        //- Name of the pressure field
        word pName_;

        volScalarField nu_;


    // Private Member Functions

        //- Read every coefficient (used by the constructor and by read())
        void readCoeffs();

        //- The pressure the law uses, floored at pMin
        tmp<volScalarField> pressure() const;

        //- Calculate and return the laminar viscosity
        tmp<volScalarField> calcNu() const;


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


    // Member Functions

        //- Return the laminar viscosity
        virtual tmp<volScalarField> nu() const
        {
            return nu_;
        }

        //- Return the laminar viscosity for patch
        virtual tmp<scalarField> nu(const label patchi) const
        {
            return nu_.boundaryField()[patchi];
        }

        //- Correct the laminar viscosity
        virtual void correct()
        {
            nu_ = calcNu();
        }

        //- Re-read the coefficients (runTimeModifiable)
        virtual bool read(const dictionary& viscosityProperties);
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace viscosityModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
