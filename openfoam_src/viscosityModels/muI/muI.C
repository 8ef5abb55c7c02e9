/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM
\*---------------------------------------------------------------------------*/

#include "muI.H"
#include "addToRunTimeSelectionTable.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace viscosityModels
{
    defineTypeNameAndDebug(muI, 0);

    addToRunTimeSelectionTable
    (
        viscosityModel,
        muI,
        dictionary
    );
}
}


// * * * * * * * * * * * * Protected Member Functions  * * * * * * * * * * * //

void Foam::viscosityModels::muI::readFrictionCoeffs()
{
    coeffs_.readEntry("mus", mus_);
    coeffs_.readEntry("mu2", mu2_);
    coeffs_.readEntry("I0", I0_);
    coeffs_.readEntry("d", d_);
    if (mus_ < 0) badCoeff("mus", mus_, ">= 0");
    if (mu2_ <= mus_) badCoeff("mu2", mu2_, "> mus");
    if (I0_ <= 0) badCoeff("I0", I0_, "> 0");
    if (d_.value() <= 0) badCoeff("d", d_.value(), "> 0");
}


Foam::tmp<Foam::volScalarField>
Foam::viscosityModels::muI::frictionCoefficient
(
    const volScalarField& gammaDot,
    const volScalarField& p
) const
{
    // I sqrt(p) and I0 sqrt(p): their ratio is I/I0 without dividing by p,
    // which may be zero at the free surface.
    const volScalarField IsqrtP(gammaDot*d_*sqrt(rho_));
    const volScalarField I0sqrtP(I0_*sqrt(p));
    const dimensionedScalar tiny("tiny", IsqrtP.dimensions(), VSMALL);

    return mus_ + (mu2_ - mus_)*IsqrtP/(IsqrtP + I0sqrtP + tiny);
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::viscosityModels::muI::muI
(
    const word& name,
    const dictionary& viscosityProperties,
    const volVectorField& U,
    const surfaceScalarField& phi
)
:
    granularViscosity(typeName, name, viscosityProperties, U, phi),
    mus_(0),
    mu2_(0),
    I0_(0),
    d_("d", dimLength, Zero)
{
    readFrictionCoeffs();
    nu_ = calcNu();
}


// ************************************************************************* //
