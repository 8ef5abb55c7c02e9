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
        viscousPressure  1;     // granular: factor on -mu div(U*), [0, 1]
        consistentFloor  0.5;   // granular: 1/(A - H1) >= this x rho/dt, (0, 1]
        CourantCells     all | grains;  // the cells whose Courant number sets
                                        // the step (default all, interFoam's)
        extrapolatePressure yes;  // granular: start from p extrapolated in time

    "granular" needs the momentum predictor: the implicit momentum solve is
    what carries the stiff viscous operator.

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

private:

    const pimpleControl& pimple_;
    method method_;
    scalar viscousPressure_;
    scalar consistentFloor_;
    bool grainsCourant_;
    bool extrapolatePressure_;

    static const Enum<method>& names()
    {
        static const Enum<method> names_
        ({
            { method::PISO, "PISO" },
            { method::granular, "granular" },
        });
        return names_;
    }

public:

    explicit couplingControls(const pimpleControl& pimple)
    :
        pimple_(pimple),
        method_(method::PISO),
        viscousPressure_(1),
        consistentFloor_(0.5),
        grainsCourant_(false),
        extrapolatePressure_(false)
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
        Info<< nl << endl;
    }

    void read()
    {
        const dictionary& dict = pimple_.dict();
        method_ = names().lookupOrDefault("coupling", dict, method::PISO);
        viscousPressure_ = dict.lookupOrDefault<scalar>("viscousPressure", 1);
        consistentFloor_ = dict.lookupOrDefault<scalar>("consistentFloor", 0.5);
        const word cells = dict.lookupOrDefault<word>("CourantCells", "all");
        if (cells != "all" && cells != "grains")
        {
            FatalIOErrorInFunction(dict)
                << "CourantCells " << cells << " is not all or grains"
                << exit(FatalIOError);
        }
        grainsCourant_ = (cells == "grains");
        extrapolatePressure_ =
            dict.lookupOrDefault<bool>("extrapolatePressure", false);

        if (viscousPressure_ < 0 || viscousPressure_ > 1)
        {
            FatalIOErrorInFunction(dict)
                << "viscousPressure " << viscousPressure_
                << " is outside [0, 1]" << exit(FatalIOError);
        }
        if (consistentFloor_ <= 0 || consistentFloor_ > 1)
        {
            FatalIOErrorInFunction(dict)
                << "consistentFloor " << consistentFloor_
                << " is outside (0, 1]" << exit(FatalIOError);
        }
        if (granular() && !pimple_.momentumPredictor())
        {
            FatalIOErrorInFunction(dict)
                << "coupling granular needs momentumPredictor yes: the"
                << " implicit momentum solve carries the viscous operator"
                << exit(FatalIOError);
        }
    }

    bool granular() const { return method_ == method::granular; }
    scalar viscousPressure() const { return viscousPressure_; }
    scalar consistentFloor() const { return consistentFloor_; }
    bool grainsCourant() const { return grainsCourant_; }
    bool extrapolatePressure() const { return extrapolatePressure_; }
};

} // End namespace foampile
} // End namespace Foam

#endif
