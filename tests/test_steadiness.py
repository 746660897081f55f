"""granflow steadiness: the log's kinetic energy and the dumps' centres of mass in time."""

from __future__ import annotations

import numpy as np
import xarray as xr
from test_cli_manners import invoke, write_run

from granular_cg.closures.steadiness import thermo_series

LOG = """LAMMPS (29 Aug 2024)
   Step          Time          Atoms        KinEng
         0   0              100            0
      1000   5              100            4000
Loop time of 1.0 on 1 procs for 1000 steps with 100 atoms
reset_timestep  0
   Step          Time          Atoms        KinEng
         0   0              300            0
      1000   1              300            10
      2000   2              300            20
Loop time of 1.0 on 2 procs for 2000 steps with 300 atoms
   Step          Time          Atoms        KinEng
      2000   2              300            20
      3000   3              300            30
Loop time of 1.0 on 2 procs for 1000 steps with 300 atoms
"""


def test_the_flow_phase_of_a_log_resumes_included(tmp_path):
    log = tmp_path / "log.lammps"
    log.write_text(LOG)
    th = thermo_series(log)
    np.testing.assert_allclose(th.time, [0, 1, 2, 3])  # settling discarded, resume joined
    np.testing.assert_allclose(th.ke, [0, 10, 20, 30])


def test_command_writes_series_and_figure(tmp_path):
    run = write_run(tmp_path / "run", 3)
    (run[0].parent / "log.lammps").write_text(LOG)
    out, fig = tmp_path / "s.nc", tmp_path / "s.png"
    res = invoke("steadiness", str(run[0].parent), "-o", str(out), "--plot", str(fig),
                 "--window", "1", "3", "--boundary-types", "none", "--dt", "0.001", "-q")
    assert res.exit_code == 0, res.output
    assert fig.read_bytes().startswith(b"\x89PNG")
    with xr.open_dataset(out) as ds:
        np.testing.assert_allclose(ds.ke.values, [0, 10, 20, 30])
        assert ds.sizes["time_dumps"] == 3 and "d_com" in ds
    res = invoke("steadiness", str(run[0].parent), "-q")
    assert res.exit_code == 2 and "--plot" in res.output
