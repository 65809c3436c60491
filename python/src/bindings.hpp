#pragma once
// The parts of the posicast._core module, one function per source.
#include <pybind11/pybind11.h>

namespace posicast::python {
void bind_streams(pybind11::module_& m);   // streams.cpp: Shaper, ShaperStream, ChainStream, _simulate, r_value
void bind_analysis(pybind11::module_& m);  // analysis.cpp: _shaper, _design, _identify, ... (direct)
void bind_moves(pybind11::module_& m);     // moves.cpp: _predict, _move, _sweep_figure, _sweep_move (direct)
void bind_commands(pybind11::module_& m);
void bind_resonance(pybind11::module_& m);  // resonance.cpp: _resonance, _excite (direct)  // commands.cpp: _run,
                                            // _options (the CLI's subcommands in-process)
}  // namespace posicast::python
