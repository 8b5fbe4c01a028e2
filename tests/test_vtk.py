"""ngcrack.export_vtk and ``ngcrack run --vtk``: a .vtu file that ParaView can read, with
the named fields and the right values (read back here with a small VTU reader), and, where
ParaView's pvpython is installed, a file that ParaView itself takes u of as a vector."""

import json
import re
import shutil
import struct
import subprocess

import numpy as np
import pytest

import ngcrack as nc
from ngcrack.cli.main import main
from ngcrack.plotting.fields import VTK_FIELDS, export_vtk

pytestmark = pytest.mark.integration


def read_vtu(path) -> dict:
    """Points and point data of a VTU file written by NGSolve's VTKOutput (appended raw
    data, UInt32 block sizes): {"Points": (n, 3), name: (n,) or (n, k)}."""
    data = path.read_bytes()
    head, _, appended = data.partition(b'<AppendedData encoding="raw">')
    assert appended, "no appended data block"
    blob = appended[appended.index(b"_") + 1:]
    text = head.decode()
    assert text.startswith("<?xml") and 'type="UnstructuredGrid"' in text
    n_points = int(re.search(r'NumberOfPoints="(\d+)"', text).group(1))
    out = {}
    for attrs in re.findall(r"<DataArray([^>]*)>", text):
        get = dict(re.findall(r'(\w+)="([^"]*)"', attrs))
        offset = int(get["offset"])
        size = struct.unpack("<I", blob[offset:offset + 4])[0]
        dtype = {"Float64": "<f8", "Float32": "<f4", "Int32": "<i4", "UInt8": "u1"}[get["type"]]
        values = np.frombuffer(blob[offset + 4:offset + 4 + size], dtype=dtype)
        k = int(get.get("NumberOfComponents", 1))
        if len(values) == n_points * k:
            values = values.reshape(n_points, k) if k > 1 else values
        out[get["Name"]] = values
    return out


@pytest.fixture(scope="module")
def result():
    return nc.solve(nc.StripProblem(peclet=10.0), nc.Discretization(order=2))


def _check(fields, *, faces="immersed"):
    for name in VTK_FIELDS:
        assert name in fields, name
        assert np.all(np.isfinite(fields[name])), name
    x = fields["Points"]
    assert x.shape[1] == 3
    # ParaView takes only 3-component arrays as vectors (Warp By Vector, Glyph): u = (u1, u2, 0)
    assert fields["u"].shape == (len(x), 3), fields["u"].shape
    np.testing.assert_array_equal(fields["u"][:, 2], 0.0)
    assert np.abs(fields["u"][:, :2]).max() > 0.5  # the in-plane components are the solution's
    right = np.isclose(x[:, 0], x[:, 0].max())
    top = np.isclose(x[:, 1], 1.0)
    face = (x[:, 0] < -1e-3) & np.isclose(x[:, 1], 0.0)
    # the boundary data, normalised by eps_inf: mu_inf = -2 at the right end, u2 = h at the top
    np.testing.assert_allclose(fields["mu"][right], -2.0, atol=1e-8)
    np.testing.assert_allclose(fields["u"][top, 1], 1.0, atol=1e-8)
    if faces == "immersed":
        np.testing.assert_allclose(fields["mu"][face], 0.0, atol=1e-8)
    far = x[:, 0] > 0.9 * x[:, 0].max()
    np.testing.assert_allclose(fields["sigma22"][far], 4.0, atol=1e-3)  # undrained far field 4 G eps


def test_export_vtk_writes_named_fields(result, tmp_path):
    with pytest.raises(FileNotFoundError, match="the folder .*sub does not exist"):
        export_vtk(result, tmp_path / "sub" / "pe10.vtu")  # no writer creates folders
    (tmp_path / "sub").mkdir()
    path = export_vtk(result, tmp_path / "sub" / "pe10.vtu")
    assert path == tmp_path / "sub" / "pe10.vtu"
    fields = read_vtu(path)
    _check(fields)
    # subdivided: more points than mesh vertices (order 2: one subdivision)
    assert len(fields["Points"]) > len(result.fields.points)


def test_export_vtk_from_a_result_file(result, tmp_path):
    """A result read back from HDF5 has no live solution: it is rebuilt from the snapshot."""
    nc.save_result(tmp_path / "r.h5", result)
    again = nc.load_result(tmp_path / "r.h5")
    assert again.solution is None
    fields = read_vtu(export_vtk(again, tmp_path / "again"))
    _check(fields)


def test_cli_run_vtk(tmp_path, capsys):
    target = tmp_path / "run"
    assert main(["run", "--Pe", "1", "--faces", "not-immersed", "--order", "2", "--vtk", str(target),
                 "--json", "--quiet", "--no-tip-fields"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["vtk"] == str(target) + ".vtu"
    _check(read_vtu(tmp_path / "run.vtu"), faces="not-immersed")


def test_cli_convergence_refuses_vtk(tmp_path, capsys):
    assert main(["convergence", "--Pe", "1", "--orders", "1:2", "--vtk", str(tmp_path / "x")]) == 2
    assert "--vtk applies to run" in capsys.readouterr().err


PARAVIEW_CHECK = """
import sys
from paraview import simple as pv
reader = pv.XMLUnstructuredGridReader(FileName=[sys.argv[1]])
reader.UpdatePipeline()
u = reader.PointData["u"]
warp = pv.WarpByVector(Input=reader, Vectors=["POINTS", "u"], ScaleFactor=0.5)
warp.UpdatePipeline()
print(u.GetNumberOfComponents(), reader.GetDataInformation().GetBounds()[3],
      warp.GetDataInformation().GetBounds()[3])
"""


@pytest.mark.skipif(shutil.which("pvpython") is None, reason="ParaView's pvpython is not installed")
def test_paraview_takes_u_as_a_vector(result, tmp_path):
    """ParaView itself (pvpython) reads u as a 3-component array and Warp By Vector moves
    the top edge x2 = h by the scale factor times u2 = h (normalised by eps_inf)."""
    vtu = export_vtk(result, tmp_path / "pv")
    script = tmp_path / "check.py"
    script.write_text(PARAVIEW_CHECK)
    proc = subprocess.run(["pvpython", "--force-offscreen-rendering", str(script), str(vtu)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    components, top, warped_top = proc.stdout.split()[-3:]
    assert int(components) == 3
    assert float(top) == pytest.approx(1.0)
    assert float(warped_top) == pytest.approx(1.0 + 0.5 * 1.0, abs=1e-6)


@pytest.mark.parametrize("option", ["--vtk", "--output"])
def test_cli_run_refuses_a_missing_folder(option, tmp_path, refused):
    """``--vtk`` into a folder that does not exist is refused like ``--output`` (exit 2, one
    line naming the option and the folder), before any solve, and creates no folder."""
    missing = tmp_path / "no" / "such"
    target = missing / ("x.h5" if option == "--output" else "x")
    refused(["run", "--Pe", "1", "--order", "1", option, target, "--quiet"], option, str(missing), "does not exist")
    assert not (tmp_path / "no").exists()
