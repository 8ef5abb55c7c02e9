/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM

Class
    Foam::viscosityModels::granularViscosity

Description
    Abstract base of the frictional (pressure- and strain-rate-dependent)
    viscosity laws of a granular phase. A frictional law states that in a
    flowing grain layer the shear stress is a friction coefficient mu times
    the pressure, |tau| = mu p, so that

        eta = mu p / gammaDot,        gammaDot = strainRate() = 2 sqrt(I2)

    which is infinite at rest. Each derived model supplies mu (a constant
    sin(phi) for MohrCoulombVonMises, mu(I) for muI); this class supplies the
    pressure, the regularisation that keeps eta finite, and the cap:

        regularisation paper:        eta = alpha + mu p / sqrt(gammaDot^2 + 4 beta)
                                           (= alpha + mu p / (2 sqrt(beta + I2)),
                                           the seed paper's Eq. 5)
        regularisation cap:          eta = mu p / gammaDot
                                           (bounded only by nuMax, as Lagree et
                                           al. 2011 and Basilisk do)
        regularisation exponential:  eta = mu p (1 - exp(-gammaDot/gammaDot0))
                                           / gammaDot
                                           (Papanastasiou 1987: exact law for
                                           gammaDot >> gammaDot0, finite
                                           mu p / gammaDot0 at rest)

        nu = min(eta / rho, nuMax),   p = max(p_field, pMin)

    p is the full pressure (p_rgh + rho g h, Pa), looked up by the name given
    in the coefficients (default p), floored at pMin because a yield stress
    must not turn negative where the pressure does. The density is the
    phase's own "rho" entry. Every coefficient is re-read by read(), so that
    editing transportProperties during a run (runTimeModifiable) takes effect.

    Only the coefficients of the chosen regularisation are required: alpha
    and beta for paper, gammaDot0 for exponential.

SourceFiles
    granularViscosity.C

\*---------------------------------------------------------------------------*/

#ifndef granularViscosity_H
#define granularViscosity_H

#include "viscosityModel.H"
#include "dimensionedScalar.H"
#include "volFields.H"
#include "Enum.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace viscosityModels
{

/*---------------------------------------------------------------------------*\
                      Class granularViscosity Declaration
\*---------------------------------------------------------------------------*/

class granularViscosity
:
    public viscosityModel
{
public:

    //- How the singular law eta = mu p / gammaDot is kept finite
    enum class regularisationType
    {
        paper,
        cap,
        exponential
    };

    //- Names of the regularisations, as written in the coefficients
    static const Enum<regularisationType> regularisationTypeNames;


protected:

    // Protected data

        //- The model's <type>Coeffs dictionary
        dictionary coeffs_;

        regularisationType regularisation_;

        //- Viscosity floor of the paper's regularisation [Pa s]
        dimensionedScalar alpha_;

        //- Strain-rate regularisation of the paper's form [1/s^2]
        dimensionedScalar beta_;

        //- Strain-rate scale of the exponential regularisation [1/s]
        dimensionedScalar gammaDot0_;

        //- Pressure floor [Pa]
        dimensionedScalar pMin_;

        //- Kinematic viscosity cap [m^2/s]
        dimensionedScalar nuMax_;

        //- Density of the phase [kg/m^3], read from the phase dictionary
        dimensionedScalar rho_;

        //- Name of the pressure field
        word pName_;

        volScalarField nu_;


    // Protected Member Functions

        //- Read the coefficients this class owns (regularisation, pressure,
        //  cap, density) from coeffs_ and viscosityProperties_
        void readGranularCoeffs();

        //- Read the derived model's own coefficients from coeffs_
        virtual void readFrictionCoeffs() = 0;

        //- The friction coefficient mu = |tau|/p at the given shear rate
        //  gammaDot [1/s] and (floored) pressure p [Pa]
        virtual tmp<volScalarField> frictionCoefficient
        (
            const volScalarField& gammaDot,
            const volScalarField& p
        ) const = 0;

        //- The pressure the law uses, floored at pMin
        tmp<volScalarField> pressure() const;

        //- eta / (mu p) - alpha / (mu p): the regularised 1/gammaDot
        tmp<volScalarField> inverseShearRate
        (
            const volScalarField& gammaDot
        ) const;

        //- Calculate and return the laminar viscosity
        tmp<volScalarField> calcNu() const;

        //- Exit with an error naming a coefficient outside its range
        void badCoeff
        (
            const word& key,
            const scalar value,
            const string& allowed
        ) const;


public:

    //- Runtime type information
    TypeName("granularViscosity");


    // Constructors

        //- Construct from components; modelType names the <type>Coeffs
        //  dictionary. Derived constructors read their own coefficients
        //  and then evaluate nu (virtual calls do not dispatch in here).
        granularViscosity
        (
            const word& modelType,
            const word& name,
            const dictionary& viscosityProperties,
            const volVectorField& U,
            const surfaceScalarField& phi
        );


    //- Destructor
    virtual ~granularViscosity() = default;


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

        //- Re-read every coefficient (runTimeModifiable)
        virtual bool read(const dictionary& viscosityProperties);
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace viscosityModels
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
