/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM
-------------------------------------------------------------------------------
    Copyright (C) 2026 The foampile authors
-------------------------------------------------------------------------------
License
    This file is part of foampile (SPDX-License-Identifier:
    GPL-3.0-or-later).

Class
    Foam::foampile::couplingControls

Description
    The pressure-velocity coupling granularInterFoam uses, read from the
    PIMPLE dictionary of system/fvSolution (and re-read every step, so an
    edit during a run takes effect):

        coupling         PISO | granular;   // default PISO (interFoam's)
        viscousPressure  0.5;   // granular: factor on -mu div(U*), [0, 1]
        consistentFloor  0.5;   // granular: 1/(A - H1) >= this x rho/dt, (0, 1]
        extrapolatePressure yes;  // granular: start from p extrapolated in time
        CourantCells     all | grains;  // the cells whose Courant number sets
                                        // the step (default all, interFoam's)
        maxCoAllCells    1;     // with grains: every cell's Courant number
                                // stays below this too (default 0: no bound)
        reportPeak       no;    // a line a step: where the grains are fastest
        maxStepOvershoot 0;     // granular: the last pressure solve goes on
                                // (its tolerance / 10, at most 3 times)
                                // until dt max(-div phi, 0), the rise above 1
                                // it leaves a full cell the next step, is at
                                // most this in every cell of grains (alpha >=
                                // 0.5); 0: its tolerance alone

    "granular" needs the momentum predictor (the implicit momentum solve is
    what carries the stiff viscous operator) and Courant numbers (maxCo,
    maxAlphaCo, maxCoAllCells) of at most 1: the coupling was measured to
    diverge at 2 on every stability map (docs/speed-accuracy.md). foampile's
    scene refuses the same values (foampile/scene/schema.py).

\*---------------------------------------------------------------------------*/

#ifndef foampile_couplingControls_H
#define foampile_couplingControls_H

#include "pimpleControl.H"
#include "Enum.H"

namespace Foam
{
namespace foampile
{

class couplingControls
{
public:

    enum class method { PISO, granular };

    //- The largest Courant number "granular" takes (maxCo, maxAlphaCo and
    //  maxCoAllCells alike)
    static constexpr scalar maxGranularCourant = 1.0;

private:

    const pimpleControl& pimple_;
    method method_;
    scalar viscousPressure_;
    scalar consistentFloor_;
    bool extrapolatePressure_;
    bool grainsCourant_;
    scalar maxCoAllCells_;
    bool reportPeak_;
    scalar maxStepOvershoot_;

    static const Enum<method>& names()
    {
        static const Enum<method> names_
        ({
            { method::PISO, "PISO" },
            { method::granular, "granular" },
        });
        return names_;
    }

    //- Exit naming an entry of dict outside its range
    static void bad
    (
        const dictionary& dict,
        const word& key,
        const scalar value,
        const char* allowed
    )
    {
        FatalIOErrorInFunction(dict)
            << key << " " << value << " is out of range: allowed " << allowed
            << exit(FatalIOError);
    }

public:

    explicit couplingControls(const pimpleControl& pimple)
    :
        pimple_(pimple),
        method_(method::PISO),
        viscousPressure_(0.5),
        consistentFloor_(0.5),
        extrapolatePressure_(false),
        grainsCourant_(false),
        maxCoAllCells_(0),
        reportPeak_(false),
        maxStepOvershoot_(0)
    {
        read();
        Info<< "Pressure-velocity coupling: " << names()[method_];
        if (granular())
        {
            Info<< " (viscousPressure " << viscousPressure_
                << ", consistentFloor " << consistentFloor_
                << ", extrapolatePressure " << extrapolatePressure_ << ")";
        }
        Info<< nl << "Courant number over: "
            << (grainsCourant_ ? "the grains (alpha >= 0.5)" : "every cell");
        if (grainsCourant_ && maxCoAllCells_ > 0)
        {
            Info<< ", and every cell below " << maxCoAllCells_;
        }
        Info<< nl << endl;
    }

    void read()
    {
        const dictionary& dict = pimple_.dict();
        method_ = names().lookupOrDefault("coupling", dict, method::PISO);
        viscousPressure_ = dict.lookupOrDefault<scalar>("viscousPressure", 0.5);
        consistentFloor_ = dict.lookupOrDefault<scalar>("consistentFloor", 0.5);
        extrapolatePressure_ =
            dict.lookupOrDefault<bool>("extrapolatePressure", false);
        const word cells = dict.lookupOrDefault<word>("CourantCells", "all");
        if (cells != "all" && cells != "grains")
        {
            FatalIOErrorInFunction(dict)
                << "CourantCells " << cells << " is not all or grains"
                << exit(FatalIOError);
        }
        grainsCourant_ = (cells == "grains");
        maxCoAllCells_ = dict.lookupOrDefault<scalar>("maxCoAllCells", 0);
        reportPeak_ = dict.lookupOrDefault<bool>("reportPeak", false);
        maxStepOvershoot_ = dict.lookupOrDefault<scalar>("maxStepOvershoot", 0);

        if (viscousPressure_ < 0 || viscousPressure_ > 1)
        {
            bad(dict, "viscousPressure", viscousPressure_, ">= 0 and <= 1");
        }
        if (consistentFloor_ <= 0 || consistentFloor_ > 1)
        {
            bad(dict, "consistentFloor", consistentFloor_, "> 0 and <= 1");
        }
        if (maxStepOvershoot_ < 0)
        {
            bad(dict, "maxStepOvershoot", maxStepOvershoot_, ">= 0 (0: off)");
        }
        if (maxCoAllCells_ < 0)
        {
            bad(dict, "maxCoAllCells", maxCoAllCells_, ">= 0 (0: no bound)");
        }
        if (!granular())
        {
            return;
        }
        if (!pimple_.momentumPredictor())
        {
            FatalIOErrorInFunction(dict)
                << "coupling granular needs momentumPredictor yes: the"
                << " implicit momentum solve carries the viscous operator"
                << exit(FatalIOError);
        }
        const dictionary& controls = pimple_.time().controlDict();
        for (const word key : {"maxCo", "maxAlphaCo"})
        {
            const scalar courant = controls.lookupOrDefault<scalar>(key, 1);
            if (courant > maxGranularCourant)
            {
                bad(controls, key, courant, "<= 1 with coupling granular");
            }
        }
        if (maxCoAllCells_ > maxGranularCourant)
        {
            bad(dict, "maxCoAllCells", maxCoAllCells_, "<= 1 with coupling granular");
        }
    }

    bool granular() const { return method_ == method::granular; }
    scalar viscousPressure() const { return viscousPressure_; }
    scalar consistentFloor() const { return consistentFloor_; }
    bool extrapolatePressure() const { return extrapolatePressure_; }
    bool grainsCourant() const { return grainsCourant_; }
    scalar maxCoAllCells() const { return maxCoAllCells_; }
    bool reportPeak() const { return reportPeak_; }
    scalar maxStepOvershoot() const { return maxStepOvershoot_; }
};

} // End namespace foampile
} // End namespace Foam

#endif
