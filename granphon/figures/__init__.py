"""Every figure of the paper, regenerated: ``granphon figures --out DIR``.

* :mod:`granphon.figures.paper` -- the discrete-model figures (figdiscretedispersion,
  figdiscretedispersionCOH) and the simulation maps (figSimNonCoh, figSimCoh):
  ``paper_fig2_*`` to ``paper_fig5_*``;
* :mod:`granphon.figures.continuum` -- ``continuum_cosserat_fcc_x.png``
  (figCossdispersion, figcosseratdispersionCOH), ``continuum_enhanced_fcc_x.png``
  (Sec. VII), and beyond the paper ``continuum_models_fcc_path.png``,
  ``continuum_curvature_directions.png``;
* :mod:`granphon.figures.boundaries` -- beyond the paper, bounded packings
  (docs/boundaries.md): ``boundaries_monolayer_bands.png``,
  ``boundaries_substrate_resonances.png``, ``boundaries_fcc001_slab.png``;
* :mod:`granphon.figures.transmission` -- beyond the paper, finite samples
  (docs/losses.md): ``transmission_complex_bands.png``, ``transmission_spectra.png``;
* :mod:`granphon.figures.summary` -- ``summary.md``: cut-off frequencies and
  long-wavelength coefficients, the paper's printed value, granphon's value, status;
* :func:`make_all` (:mod:`granphon.figures.make`) -- all of them.

Every function checks its output files before any work and overwrites existing
ones (:func:`granphon.io.check_output_path`; ``force`` is accepted and ignored).  Frequencies are
normalised by the longitudinal cut-off ``omega_L^c = sqrt(8 (K_N + K_S) / m)`` as in
the paper; the beads are :func:`granphon.paper_crystal`'s (a = 2 mm, rho_b =
2000 kg/m^3, E = 69 GPa, nu = 0.3, F_N^0 = 2 mN).
"""

from .continuum import make_figures
from .make import make_all
from .paper import discrete_figures, simulation_figures
from .summary import summary_table

__all__ = ["make_all", "discrete_figures", "simulation_figures", "summary_table", "make_figures"]
