/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM

Class
    Foam::functionObjects::grainsAtRest

Description
    Watches the granular phase of a two-phase run and ends the run once the
    grains are at rest.

    At every time step it records, per metre of depth of a 2D mesh:
      - kineticEnergy: sum of 0.5 rho alpha |U|^2 V        [J/m]
      - grainVolume:   sum of alpha V                       [m^2]
      - peakSpeed:     max |U| over cells with alpha > alphaBulk [m/s]
      - front:         max x of cells with alpha > alphaBulk  [m]
      - atRest:        1 once peakSpeed < restSpeed has held for restDuration

    The peak speed is taken over the bulk of the grains only (alpha above
    alphaBulk), because the smeared interface and the air move for reasons of
    their own (interface compression, spurious currents). Once at rest, after
    checkFrom, the run is written and ended.

Usage
    \verbatim
    grainsAtRest
    {
        type            grainsAtRest;
        libs            ("libfoampile.so");
        alpha           alpha.grains;
        U               U;            // optional
        rho             2600;         // [kg/m^3] grain density
        alphaBulk       0.5;          // optional
        restSpeed       0.005;        // [m/s]
        restDuration    0.05;         // [s]
        checkFrom       0.1;          // [s] no stop before this time
        endRun          true;         // optional: only record when false
    }
    \endverbatim

SourceFiles
    grainsAtRest.C

\*---------------------------------------------------------------------------*/

#ifndef functionObjects_grainsAtRest_H
#define functionObjects_grainsAtRest_H

#include "fvMeshFunctionObject.H"
#include "writeFile.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

namespace Foam
{
namespace functionObjects
{

/*---------------------------------------------------------------------------*\
                        Class grainsAtRest Declaration
\*---------------------------------------------------------------------------*/

class grainsAtRest
:
    public fvMeshFunctionObject,
    public writeFile
{
    // Private data

        word alphaName_;
        word UName_;
        scalar rho_;
        scalar alphaBulk_;
        scalar restSpeed_;
        scalar restDuration_;
        scalar checkFrom_;
        bool endRun_;

        //- Time since which the peak speed has stayed below restSpeed
        //  (negative while it has not)
        scalar restSince_;


    // Private Member Functions

        //- Product of the mesh extents in its empty directions [m]
        scalar depth() const;

        void writeFileHeader(Ostream& os);


public:

    //- Runtime type information
    TypeName("grainsAtRest");


    // Constructors

        grainsAtRest
        (
            const word& name,
            const Time& runTime,
            const dictionary& dict
        );

        grainsAtRest(const grainsAtRest&) = delete;
        void operator=(const grainsAtRest&) = delete;


    //- Destructor
    virtual ~grainsAtRest() = default;


    // Member Functions

        virtual bool read(const dictionary& dict);

        //- Measure, record, and end the run once at rest
        virtual bool execute();

        //- Nothing more to write: execute() records every step
        virtual bool write();
};


// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

} // End namespace functionObjects
} // End namespace Foam

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

#endif

// ************************************************************************* //
