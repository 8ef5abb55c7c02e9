/*---------------------------------------------------------------------------*\
    foampile: granular column collapse with OpenFOAM
-------------------------------------------------------------------------------
    Copyright (C) 2026 The foampile authors
-------------------------------------------------------------------------------
License
    This file is part of foampile (SPDX-License-Identifier:
    GPL-3.0-or-later).

Class
    Foam::foampile::cachedReconstruct

Description
    fvc::reconstruct (a cell vector from face fluxes) with its geometric part
    computed once: fvc::reconstruct inverts inv(sum_f Sf Sf/|Sf|) in every
    cell on every call, and the coupling calls it twice per corrector on a
    mesh that never moves. The result is fvc::reconstruct's to round-off.

\*---------------------------------------------------------------------------*/

#ifndef foampile_cachedReconstruct_H
#define foampile_cachedReconstruct_H

#include "fvCFD.H"
#include "extrapolatedCalculatedFvPatchFields.H"

namespace Foam
{
namespace foampile
{

class cachedReconstruct
{
    const fvMesh& mesh_;
    const surfaceVectorField SfHat_;
    const volTensorField invSfHatSf_;

public:

    explicit cachedReconstruct(const fvMesh& mesh)
    :
        mesh_(mesh),
        SfHat_("SfHat", mesh.Sf()/mesh.magSf()),
        invSfHatSf_("invSfHatSf", inv(fvc::surfaceSum(SfHat_*mesh.Sf())))
    {}

    tmp<volVectorField> operator()(const surfaceScalarField& ssf) const
    {
        tmp<volVectorField> tU
        (
            new volVectorField
            (
                IOobject
                (
                    "volIntegrate(" + ssf.name() + ')',
                    ssf.instance(),
                    mesh_,
                    IOobject::NO_READ,
                    IOobject::NO_WRITE
                ),
                invSfHatSf_ & fvc::surfaceSum(SfHat_*ssf),
                extrapolatedCalculatedFvPatchField<vector>::typeName
            )
        );
        tU.ref().correctBoundaryConditions();
        return tU;
    }

    tmp<volVectorField> operator()
    (
        const tmp<surfaceScalarField>& tssf
    ) const
    {
        tmp<volVectorField> tU((*this)(tssf()));
        tssf.clear();
        return tU;
    }
};

} // End namespace foampile
} // End namespace Foam

#endif
