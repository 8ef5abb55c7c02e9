/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM
\*---------------------------------------------------------------------------*/

#include "MohrCoulombVonMises.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"
#include "surfaceFields.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace viscosityModels
{
    defineTypeNameAndDebug(MohrCoulombVonMises, 0);

    addToRunTimeSelectionTable
    (
        viscosityModel,
        MohrCoulombVonMises,
        dictionary
    );
}
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::viscosityModels::MohrCoulombVonMises::readCoeffs()
{
    MohrCoulombVonMisesCoeffs_.readEntry("frictionAngle", frictionAngle_);
    if (frictionAngle_ <= 0 || frictionAngle_ >= 90)
    {
        FatalIOErrorInFunction(MohrCoulombVonMisesCoeffs_)
            << "frictionAngle " << frictionAngle_
            << " deg is outside (0, 90) deg" << exit(FatalIOError);
    }
    MohrCoulombVonMisesCoeffs_.readEntry("alpha", alpha_);
    MohrCoulombVonMisesCoeffs_.readEntry("beta", beta_);
    MohrCoulombVonMisesCoeffs_.readEntry("pMin", pMin_);
    MohrCoulombVonMisesCoeffs_.readEntry("nuMax", nuMax_);
    pName_ = MohrCoulombVonMisesCoeffs_.lookupOrDefault<word>("p", "p");

    // The density belongs to the phase, not to the law: read it from there
    viscosityProperties_.readEntry("rho", rho_);
}


Foam::tmp<Foam::volScalarField>
Foam::viscosityModels::MohrCoulombVonMises::pressure() const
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
Foam::viscosityModels::MohrCoulombVonMises::calcNu() const
{
    const scalar sinPhi =
        Foam::sin(frictionAngle_*constant::mathematical::pi/180.0);

    // The paper's I2 (its Eq. 2): strainRate() is sqrt(2)|symm(grad U)|
    const volScalarField I2(0.25*sqr(strainRate()));

    const volScalarField eta
    (
        alpha_ + pressure()*sinPhi/(2.0*sqrt(beta_ + I2))
    );

    return min(eta/rho_, nuMax_);
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::viscosityModels::MohrCoulombVonMises::MohrCoulombVonMises
(
    const word& name,
    const dictionary& viscosityProperties,
    const volVectorField& U,
    const surfaceScalarField& phi
)
:
    viscosityModel(name, viscosityProperties, U, phi),
    MohrCoulombVonMisesCoeffs_
    (
        viscosityProperties.optionalSubDict(typeName + "Coeffs")
    ),
    frictionAngle_(0),
    alpha_("alpha", dimDynamicViscosity, Zero),
    beta_("beta", dimless/sqr(dimTime), Zero),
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
    readCoeffs();
    nu_ = calcNu();
}


// * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * * //

bool Foam::viscosityModels::MohrCoulombVonMises::read
(
    const dictionary& viscosityProperties
)
{
    viscosityModel::read(viscosityProperties);

    MohrCoulombVonMisesCoeffs_ =
        viscosityProperties.optionalSubDict(typeName + "Coeffs");

    readCoeffs();

    return true;
}


// ************************************************************************* //
