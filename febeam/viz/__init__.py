"""Presentation: matplotlib figures, Rerun recordings and ParaView export.

Nothing here computes an analysis; every function draws or writes a result
object made elsewhere.  The submodules import their heavy dependencies
(matplotlib, rerun, meshio) themselves, so ``import febeam.viz`` is cheap:

* :mod:`febeam.viz.shapes` -- deflected shapes of a system from DOF vectors;
* :mod:`febeam.viz.figures` -- the paper's figures and model plots (matplotlib);
* :mod:`febeam.viz.rerun_log` -- .rrd recordings and their default blueprint;
* :mod:`febeam.viz.rrd_read` -- reading a recording back (tests, scripts);
* :mod:`febeam.viz.export` -- VTK/XDMF files for ParaView (meshio).
"""
