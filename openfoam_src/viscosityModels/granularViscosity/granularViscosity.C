/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM
\*---------------------------------------------------------------------------*/

#include "granularViscosity.H"
#include "surfaceFields.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace viscosityModels
{
    defineTypeNameAndDebug(granularViscosity, 0);
}
}


const Foam::Enum
<
    Foam::viscosityModels::granularViscosity::regularisationType
>
Foam::viscosityModels::granularViscosity::regularisationTypeNames
({
    { regularisationType::paper, "paper" },
    { regularisationType::cap, "cap" },
    { regularisationType::exponential, "exponential" },
});


// * * * * * * * * * * * * Protected Member Functions  * * * * * * * * * * * //

void Foam::viscosityModels::granularViscosity::badCoeff
(
    const word& key,
    const scalar value,
    const string& allowed
) const
{
    FatalIOErrorInFunction(coeffs_)
        << key << " " << value << " is outside its range: allowed "
        << allowed.c_str() << exit(FatalIOError);
}


void Foam::viscosityModels::granularViscosity::readGranularCoeffs()
{
    // The paper's form is the default, so that dictionaries written before
    // the choice existed keep their meaning.
    regularisation_ = regularisationTypeNames.getOrDefault
    (
        "regularisation",
        coeffs_,
        regularisationType::paper
    );

    switch (regularisation_)
    {
        case regularisationType::paper:
        {
            coeffs_.readEntry("alpha", alpha_);
            coeffs_.readEntry("beta", beta_);
            if (alpha_.value() < 0) badCoeff("alpha", alpha_.value(), ">= 0");
            if (beta_.value() <= 0) badCoeff("beta", beta_.value(), "> 0");
            break;
        }
        case regularisationType::cap:
        {
            break;
        }
        case regularisationType::exponential:
        {
            coeffs_.readEntry("gammaDot0", gammaDot0_);
            if (gammaDot0_.value() <= 0)
            {
                badCoeff("gammaDot0", gammaDot0_.value(), "> 0");
            }
            break;
        }
    }

    coeffs_.readEntry("pMin", pMin_);
    coeffs_.readEntry("nuMax", nuMax_);
    if (pMin_.value() < 0) badCoeff("pMin", pMin_.value(), ">= 0");
    if (nuMax_.value() <= 0) badCoeff("nuMax", nuMax_.value(), "> 0");
    pName_ = coeffs_.getOrDefault<word>("p", "p");

    // The density belongs to the phase, not to the law: read it from there
    viscosityProperties_.readEntry("rho", rho_);
}


Foam::tmp<Foam::volScalarField>
Foam::viscosityModels::granularViscosity::pressure() const
{
    const objectRegistry& db = U_.db();

    // The solver registers p only after it has built the mixture, so the
    // very first evaluation (at rest, where U = 0) falls back to the floor.
    if (db.foundObject<volScalarField>(pName_))
    {
        return max(db.lookupObject<volScalarField>(pName_), pMin_);
    }

    return tmp<volScalarField>
    (
        new volScalarField
        (
            IOobject
            (
                "pFloor",
                U_.time().timeName(),
                db,
                IOobject::NO_READ,
                IOobject::NO_WRITE,
                false
            ),
            U_.mesh(),
            pMin_
        )
    );
}


Foam::tmp<Foam::volScalarField>
Foam::viscosityModels::granularViscosity::inverseShearRate
(
    const volScalarField& gammaDot
) const
{
    switch (regularisation_)
    {
        case regularisationType::paper:
        {
            // 1/(2 sqrt(beta + I2)) with the paper's I2 = gammaDot^2/4
            return 1.0/(2.0*sqrt(beta_ + 0.25*sqr(gammaDot)));
        }
        case regularisationType::cap:
        {
            // Only a cell exactly at rest meets the floor; nuMax caps it.
            const dimensionedScalar gammaDotMin
            (
                "gammaDotMin",
                dimless/dimTime,
                SMALL
            );
            return 1.0/max(gammaDot, gammaDotMin);
        }
        case regularisationType::exponential:
        {
            // (1 - exp(-x))/x with x = gammaDot/gammaDot0; below x = 1e-8
            // the ratio is 1 to within 1e-8, and x = 0 must not give 0/0.
            const volScalarField x(max(gammaDot/gammaDot0_, scalar(1e-8)));
            return (1.0 - exp(-x))/(x*gammaDot0_);
        }
    }

    FatalErrorInFunction
        << "unknown regularisation" << exit(FatalError);
    return nullptr;
}


Foam::tmp<Foam::volScalarField>
Foam::viscosityModels::granularViscosity::calcNu() const
{
    const volScalarField gammaDot(strainRate());
    const volScalarField p(pressure());

    volScalarField eta
    (
        frictionCoefficient(gammaDot, p)*p*inverseShearRate(gammaDot)
    );
    if (regularisation_ == regularisationType::paper)
    {
        eta += alpha_;
    }

    return min(eta/rho_, nuMax_);
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::viscosityModels::granularViscosity::granularViscosity
(
    const word& modelType,
    const word& name,
    const dictionary& viscosityProperties,
    const volVectorField& U,
    const surfaceScalarField& phi
)
:
    viscosityModel(name, viscosityProperties, U, phi),
    coeffs_(viscosityProperties.optionalSubDict(modelType + "Coeffs")),
    regularisation_(regularisationType::paper),
    alpha_("alpha", dimDynamicViscosity, Zero),
    beta_("beta", dimless/sqr(dimTime), Zero),
    gammaDot0_("gammaDot0", dimless/dimTime, Zero),
    pMin_("pMin", dimPressure, Zero),
    nuMax_("nuMax", dimViscosity, Zero),
    rho_("rho", dimDensity, Zero),
    pName_("p"),
    nu_
    (
        IOobject
        (
            name,
            U_.time().timeName(),
            U_.db(),
            IOobject::NO_READ,
            IOobject::AUTO_WRITE
        ),
        U_.mesh(),
        dimensionedScalar(name, dimViscosity, Zero)
    )
{
    readGranularCoeffs();
}


// * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * * //

bool Foam::viscosityModels::granularViscosity::read
(
    const dictionary& viscosityProperties
)
{
    viscosityModel::read(viscosityProperties);

    coeffs_ = viscosityProperties.optionalSubDict(type() + "Coeffs");

    readGranularCoeffs();
    readFrictionCoeffs();

    return true;
}


// ************************************************************************* //
