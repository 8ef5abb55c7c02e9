"""The one place that reads and writes OpenFOAM's files: every other module goes through here.

Callers use the package as one namespace (``from ..openfoam import files``; ``files.written_times``).
Its modules, one concern each (as foamlib keeps parsing, serialisation and I/O apart):

- ``dictionaries``: dictionary files, edited or read through PyFoam's ``ParsedParameterFile``, the
  FoamFile header, the numbers as OpenFOAM reads them, and whole-or-nothing writes of any text.
- ``fields``: cell fields, read through fluidfoam (serial and decomposed cases alike), checked
  against the mesh's size; what fluidfoam misreads (a field of ten cells or fewer, written on one
  line, or a list of equal values written ``N{value}``) through PyFoam, as the dictionary it also is.

One reader per kind of file: PyFoam for dictionaries (and headers, lists), fluidfoam for fields,
foampile's own code for logs and the function objects' tables only.
- ``layout``: where a case keeps what: its written times, processor folders and mesh, whether a
  time folder was written whole.
- ``logs``: the solver's log lines foampile reads and the ``grainsAtRest`` function object's table,
  across restart segments.

wmake's ``Make/files`` and ``Make/options`` are read beside their only user, ``openfoam/wmake.py``.
"""

from .dictionaries import (
    case_application,
    case_libraries,
    foam_number,
    read_dictionary,
    read_header,
    read_list,
    set_entries,
    write_text,
)
from .fields import cell_centres, field_classes, read_cell_fields, read_scalar, read_vector
from .layout import (
    cell_count,
    data_root,
    has_mesh,
    processor_count,
    processor_roots,
    time_folder_complete,
    time_value,
    written_times,
)
from .logs import (
    GRAINS_AT_REST,
    GRAINS_AT_REST_COLUMNS,
    NO_COST,
    LogLine,
    SolverCost,
    StepWork,
    grain_fraction_peak,
    grains_at_rest_segments,
    parse_log_line,
    read_grains_at_rest,
    solver_cost,
    solver_iterations,
    step_work,
    steps_recorded,
)

__all__ = [
    "GRAINS_AT_REST",
    "GRAINS_AT_REST_COLUMNS",
    "LogLine",
    "NO_COST",
    "SolverCost",
    "case_application",
    "case_libraries",
    "cell_centres",
    "cell_count",
    "data_root",
    "field_classes",
    "foam_number",
    "grains_at_rest_segments",
    "has_mesh",
    "parse_log_line",
    "processor_count",
    "processor_roots",
    "read_cell_fields",
    "read_dictionary",
    "read_grains_at_rest",
    "read_header",
    "read_list",
    "read_scalar",
    "read_vector",
    "set_entries",
    "solver_cost",
    "grain_fraction_peak",
    "solver_iterations",
    "step_work",
    "steps_recorded",
    "StepWork",
    "time_folder_complete",
    "time_value",
    "write_text",
    "written_times",
]
