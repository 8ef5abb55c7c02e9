/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM

Class
    Foam::functionObjects::gravityRamp

Description
    Raises gravity linearly from zero to its full value over the first
    rampTime seconds, as the seed paper does over 0.01 s.

    interFoam reads g once and builds from it the fields gh = g.C - ghRef and
    ghf = g.Cf - ghRef, through which gravity enters the pressure equation
    and p = p_rgh + rho gh. This function object keeps their full values and
    scales all three by min(1, t/rampTime) before each time step.

Usage
    \verbatim
    gravityRamp
    {
        type            gravityRamp;
        libs            ("libfoampile.so");
        rampTime        0.01;     // [s]
    }
    \endverbatim

SourceFiles
    gravityRamp.C

\*---------------------------------------------------------------------------*/

#ifndef functionObjects_gravityRamp_H
#define functionObjects_gravityRamp_H

#include "fvMeshFunctionObject.H"
#include "volFields.H"
#include "surfaceFields.H"
#include "uniformDimensionedFields.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace functionObjects
{

/*---------------------------------------------------------------------------*\
                        Class gravityRamp Declaration
\*---------------------------------------------------------------------------*/

class gravityRamp
:
    public fvMeshFunctionObject
{
    // Private data

        scalar rampTime_;

        //- Full gravity and the full gh, ghf (cells or faces, and patches),
        //  kept at construction
        vector g0_;
        scalarField gh0_;
        List<scalarField> ghPatches0_;
        scalarField ghf0_;
        List<scalarField> ghfPatches0_;


    // Private Member Functions

        //- The solver's g
        uniformDimensionedVectorField& gravity() const;

        //- Scale g, gh and ghf for time t
        void apply(const scalar t);


public:

    //- Runtime type information
    TypeName("gravityRamp");


    // Constructors

        gravityRamp
        (
            const word& name,
            const Time& runTime,
            const dictionary& dict
        );

        gravityRamp(const gravityRamp&) = delete;
        void operator=(const gravityRamp&) = delete;


    //- Destructor
    virtual ~gravityRamp() = default;


    // Member Functions

        virtual bool read(const dictionary& dict);

        //- Set gravity for the coming time step
        virtual bool execute();

        virtual bool write();
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace functionObjects
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
