"""One BLAS thread unless the caller asked otherwise (imported before numpy, by the package).

The numpy work of this package is many small dense problems: the DC solves of the linear
Monte Carlo (50 to 300 unknowns, ``spice.mna``), products of a few thousand boards by a few
thousand slopes. BLAS threads do not speed those up and, on a machine whose cores are busy
(the ngspice workers, other jobs), their spinning made the model of pseudo-triangular 3.7
times slower (23.7 s against 6.4 s at load 16; docs/performance.md). A variable already set
(``OPENBLAS_NUM_THREADS=2 resolver-circuits ...``) wins; numpy imported before this package
keeps whatever it started with.
"""

import os

for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")
