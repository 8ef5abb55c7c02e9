/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM
\*---------------------------------------------------------------------------*/

#include "MohrCoulombVonMises.H"
#include "addToRunTimeSelectionTable.H"
#include "mathematicalConstants.H"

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


// * * * * * * * * * * * * Protected Member Functions  * * * * * * * * * * * //

void Foam::viscosityModels::MohrCoulombVonMises::readFrictionCoeffs()
{
    coeffs_.readEntry("frictionAngle", frictionAngle_);
    if (frictionAngle_ <= 0 || frictionAngle_ >= 90)
    {
        badCoeff("frictionAngle", frictionAngle_, "> 0 and < 90 deg");
    }
}


Foam::tmp<Foam::volScalarField>
Foam::viscosityModels::MohrCoulombVonMises::frictionCoefficient
(
    const volScalarField& gammaDot,
    const volScalarField& p
) const
{
    const scalar sinPhi =
        Foam::sin(frictionAngle_*constant::mathematical::pi/180.0);

    return tmp<volScalarField>
    (
        new volScalarField
        (
            IOobject
            (
                "mu",
                U_.time().timeName(),
                U_.db(),
                IOobject::NO_READ,
                IOobject::NO_WRITE,
                false
            ),
            U_.mesh(),
            dimensionedScalar("sinPhi", dimless, sinPhi)
        )
    );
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
    granularViscosity(typeName, name, viscosityProperties, U, phi),
    frictionAngle_(0)
{
    readFrictionCoeffs();
    nu_ = calcNu();
}


// ************************************************************************* //
