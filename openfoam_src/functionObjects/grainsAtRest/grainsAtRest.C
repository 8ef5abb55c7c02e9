/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM
\*---------------------------------------------------------------------------*/

#include "grainsAtRest.H"
#include "volFields.H"
#include "addToRunTimeSelectionTable.H"

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace functionObjects
{
    defineTypeNameAndDebug(grainsAtRest, 0);

    addToRunTimeSelectionTable
    (
        functionObject,
        grainsAtRest,
        dictionary
    );
}
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

Foam::scalar Foam::functionObjects::grainsAtRest::depth() const
{
    const vector span(mesh_.bounds().span());
    const Vector<label>& directions = mesh_.geometricD();

    scalar d = 1;
    for (direction cmpt = 0; cmpt < vector::nComponents; ++cmpt)
    {
        if (directions[cmpt] == -1)
        {
            d *= span[cmpt];
        }
    }
    return d;
}


void Foam::functionObjects::grainsAtRest::writeFileHeader(Ostream& os)
{
    writeHeader(os, "Grains at rest: per metre of depth of a 2D mesh");
    writeHeaderValue(os, "restSpeed [m/s]", restSpeed_);
    writeHeaderValue(os, "restDuration [s]", restDuration_);
    writeHeaderValue(os, "alphaBulk", alphaBulk_);
    writeCommented(os, "Time");
    writeTabbed(os, "kineticEnergy");
    writeTabbed(os, "grainVolume");
    writeTabbed(os, "peakSpeed");
    writeTabbed(os, "front");
    writeTabbed(os, "atRest");
    os  << endl;
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::functionObjects::grainsAtRest::grainsAtRest
(
    const word& name,
    const Time& runTime,
    const dictionary& dict
)
:
    fvMeshFunctionObject(name, runTime, dict),
    writeFile(mesh_, name, typeName, dict),
    alphaName_(),
    UName_("U"),
    rho_(0),
    alphaBulk_(0.5),
    restSpeed_(0),
    restDuration_(0),
    checkFrom_(0),
    endRun_(true),
    restSince_(-1)
{
    read(dict);
    writeFileHeader(file());
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

bool Foam::functionObjects::grainsAtRest::read(const dictionary& dict)
{
    fvMeshFunctionObject::read(dict);
    writeFile::read(dict);

    dict.readEntry("alpha", alphaName_);
    UName_ = dict.lookupOrDefault<word>("U", "U");
    dict.readEntry("rho", rho_);
    alphaBulk_ = dict.lookupOrDefault<scalar>("alphaBulk", 0.5);
    dict.readEntry("restSpeed", restSpeed_);
    dict.readEntry("restDuration", restDuration_);
    checkFrom_ = dict.lookupOrDefault<scalar>("checkFrom", 0);
    endRun_ = dict.lookupOrDefault<bool>("endRun", true);

    return true;
}


bool Foam::functionObjects::grainsAtRest::execute()
{
    const volScalarField& alpha =
        mesh_.lookupObject<volScalarField>(alphaName_);
    const volVectorField& U = mesh_.lookupObject<volVectorField>(UName_);

    const scalarField& V = mesh_.V();
    const scalarField magSqrU(magSqr(U.primitiveField()));
    const scalar d = depth();

    const scalar kineticEnergy =
        gSum(0.5*rho_*alpha.primitiveField()*magSqrU*V)/d;
    const scalar grainVolume = gSum(alpha.primitiveField()*V)/d;

    scalar peakSpeed = 0;
    scalar front = -GREAT;
    const vectorField& C = mesh_.C().primitiveField();
    forAll(alpha, celli)
    {
        if (alpha[celli] > alphaBulk_)
        {
            peakSpeed = max(peakSpeed, Foam::sqrt(magSqrU[celli]));
            front = max(front, C[celli].x());
        }
    }
    reduce(peakSpeed, maxOp<scalar>());
    reduce(front, maxOp<scalar>());

    const scalar t = time_.value();
    if (peakSpeed < restSpeed_ && t >= checkFrom_)
    {
        if (restSince_ < 0)
        {
            restSince_ = t;
        }
    }
    else
    {
        restSince_ = -1;
    }
    const bool atRest = restSince_ >= 0 && t - restSince_ >= restDuration_;

    Log << type() << " " << name() << ": kineticEnergy " << kineticEnergy
        << " grainVolume " << grainVolume << " peakSpeed " << peakSpeed
        << " front " << front << " atRest " << atRest << endl;

    if (writeToFile())
    {
        writeCurrentTime(file());
        file()
            << tab << kineticEnergy << tab << grainVolume
            << tab << peakSpeed << tab << front
            << tab << label(atRest) << endl;
    }

    if (atRest && endRun_)
    {
        Info<< type() << " " << name() << ": grains at rest since t = "
            << restSince_ << " s (peak speed below " << restSpeed_
            << " m/s for " << restDuration_ << " s): ending the run"
            << nl << endl;

        const_cast<Time&>(time_).writeAndEnd();
    }

    return true;
}


bool Foam::functionObjects::grainsAtRest::write()
{
    return true;
}


// ************************************************************************* //
