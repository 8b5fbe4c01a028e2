"""HDF5 result files: round trip, provenance, restorable solution, bad files, atomicity."""

from __future__ import annotations

import datetime as dt
import json
import re

import h5py
import numpy as np
import pytest

import ngcrack
from ngcrack.io import results as store
from ngcrack.physics.jintegral import j_domain
from ngcrack.result import FIELD_NORMALISATION, PROFILE_NORMALISATION

pytestmark = pytest.mark.integration


@pytest.fixture(scope="module")
def result():
    problem = ngcrack.StripProblem(peclet=5.0, faces="not-immersed", poisson_ratio=0.3)
    return ngcrack.solve(problem, ngcrack.Discretization(order=2, jintegral_radii=(0.4, 0.7)),
                         keep_solution=True, snapshot=True)


@pytest.fixture(scope="module")
def saved(result, tmp_path_factory):
    path = tmp_path_factory.mktemp("store") / "run.h5"
    ngcrack.save_result(path, result)
    return path


def test_round_trip(result, saved):
    back = ngcrack.load_result(saved)
    assert back.problem == result.problem
    assert back.discretization == result.discretization
    for key in ("J_over_Je", "KI_over_Ke", "J_spread", "ndof", "jintegral_radii",
                "timings", "diagnostics", "flags"):
        assert getattr(back, key) == getattr(result, key), key
    assert list(back.timings) == list(result.timings)
    np.testing.assert_array_equal(back.J_domains, result.J_domains)
    for key in ("x1", "opening", "sigma22", "mu"):
        np.testing.assert_array_equal(getattr(back.profiles, key), getattr(result.profiles, key))
    f, g = result.fields, back.fields
    np.testing.assert_array_equal(g.points, f.points)
    np.testing.assert_array_equal(g.triangles, f.triangles)
    assert list(g.values) == list(f.values)
    for key in f.values:
        np.testing.assert_array_equal(g.values[key], f.values[key])
    assert g.mesh_vol == f.mesh_vol
    assert g.orders == f.orders
    # the same numbers, renumbered to the mesh read back from mesh_vol
    np.testing.assert_array_equal(np.sort(g.coefficients), np.sort(f.coefficients))
    assert back.solution is None
    assert back.summary() == result.summary()


def test_layout_and_provenance(result, saved):
    with h5py.File(saved, "r") as h5:
        attrs = h5.attrs
        assert attrs["format"] == "ngcrack-result" and attrs["format_version"] == 1
        for key in ("ngcrack_version", "ngsolve_version", "netgen_version", "git_commit",
                    "created", "python_version"):
            assert isinstance(attrs[key], str) and attrs[key], key
        assert attrs["ngcrack_version"] == ngcrack.__version__
        assert attrs["git_commit"] == "unknown" or re.fullmatch(r"[0-9a-f]{40}", attrs["git_commit"])
        created = dt.datetime.fromisoformat(attrs["created"])
        assert created.utcoffset() == dt.timedelta(0)
        assert json.loads(attrs["problem"]) == result.problem.to_dict()
        assert json.loads(attrs["discretization"]) == result.discretization.to_dict()
        assert attrs["peclet"] == 5.0 and attrs["faces"] == "not-immersed" and attrs["order"] == 2
        assert attrs["tip_levels_resolved"] >= 1
        assert h5["scalars/J_over_Je"][()] == result.J_over_Je
        assert h5["scalars/ndof"][()] == result.ndof
        assert "wall_s" in h5["scalars/timings"]
        np.testing.assert_array_equal(h5["jintegral/radii"][()], [0.4, 0.7])
        for key, text in PROFILE_NORMALISATION.items():
            if getattr(result.profiles, key) is None:  # e.g. the traction without a zone
                assert key not in h5["profiles"]
                continue
            assert h5["profiles"][key].attrs["normalisation"] == text
        for key in result.fields.values:
            assert h5["fields"][key].attrs["normalisation"] == FIELD_NORMALISATION[key]
        assert h5["fields/mesh_vol"].dtype.kind == "V"
        assert h5["fields/coefficients"].attrs["numbering"] == "vol"


def test_restored_solution_reproduces_vertex_values_and_J(result, saved):
    sol = store.restore_solution(saved)  # checks the vertex values itself
    mesh, gfu, law = sol["mesh"], sol["gfu"], sol["law"]
    u1, u2, mu = gfu.components
    pts = result.fields.points
    mp = mesh(pts[:, 0], pts[:, 1])
    eps = result.problem.applied_strain
    for name, cf in (("u1", u1), ("u2", u2), ("mu", mu)):
        np.testing.assert_allclose(cf(mp).ravel() / eps, result.fields.values[name],
                                   rtol=0, atol=1e-10 * np.abs(result.fields.values[name]).max())
    order = 2 * result.fields.orders[0] + 4
    J = np.array([j_domain(law, mesh, {"u1": u1, "u2": u2, "mu": mu}, r, order=order)
                  for r in result.jintegral_radii]) / (4 * eps ** 2)
    np.testing.assert_allclose(J, result.J_domains, rtol=1e-10)


def test_restore_from_live_result(result):
    sol = store.restore_solution(result)
    assert sol["gfu"].space.ndof == result.ndof


def test_live_numbering_is_refused(result):
    """Without the live mesh, coefficients in its numbering cannot be restored: say so."""
    import copy

    detached = copy.copy(result)
    detached.solution = None
    with pytest.raises(ValueError, match="numbering"):
        store.restore_solution(detached)


def test_no_snapshot_round_trip(tmp_path):
    r = ngcrack.solve(ngcrack.StripProblem(peclet=1.0), ngcrack.Discretization(order=1),
                      keep_solution=False, snapshot=False)
    back = ngcrack.load_result(ngcrack.save_result(tmp_path / "r.h5", r))
    assert back.fields is None and back.J_over_Je == r.J_over_Je
    with pytest.raises(ValueError, match="no field snapshot"):
        store.restore_solution(tmp_path / "r.h5")


def test_foreign_hdf5_file(tmp_path):
    path = tmp_path / "foreign.h5"
    with h5py.File(path, "w") as h5:
        h5["data"] = np.arange(3)
    with pytest.raises(ValueError, match=re.escape(str(path))) as info:
        ngcrack.load_result(path)
    assert "not an ngcrack result file" in str(info.value)


def test_not_hdf5_file(tmp_path):
    path = tmp_path / "notes.h5"
    path.write_text("not a result\n")
    with pytest.raises(ValueError, match=re.escape(str(path))):
        ngcrack.load_result(path)


def test_truncated_file(saved, tmp_path):
    data = saved.read_bytes()
    for n, size in enumerate((len(data) // 2, 1000, 0)):
        path = tmp_path / f"truncated{n}.h5"
        path.write_bytes(data[:size])
        with pytest.raises(ValueError, match=re.escape(str(path))):
            ngcrack.load_result(path)


def test_newer_format_version(saved, tmp_path):
    path = tmp_path / "future.h5"
    path.write_bytes(saved.read_bytes())
    with h5py.File(path, "a") as h5:
        h5.attrs["format_version"] = 99
    with pytest.raises(ValueError, match="format_version 99"):
        ngcrack.load_result(path)


def test_incomplete_file(saved, tmp_path):
    path = tmp_path / "incomplete.h5"
    path.write_bytes(saved.read_bytes())
    with h5py.File(path, "a") as h5:
        del h5["jintegral"]
    with pytest.raises(ValueError, match=re.escape(str(path))):
        ngcrack.load_result(path)


def test_atomic_write_leaves_no_temp_files(result, tmp_path):
    target = tmp_path / "run.h5"
    ngcrack.save_result(target, result)
    ngcrack.save_result(target, result)  # overwrite in place
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.h5"]


def test_failed_write_keeps_old_file(result, tmp_path, monkeypatch):
    target = tmp_path / "run.h5"
    ngcrack.save_result(target, result)
    before = target.read_bytes()

    def broken(h5, res):
        h5.attrs["format"] = "ngcrack-result"
        raise KeyboardInterrupt  # as if the run were killed mid-write

    monkeypatch.setattr(store, "_write", broken)
    with pytest.raises(KeyboardInterrupt):
        ngcrack.save_result(target, result)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.h5"]
    assert target.read_bytes() == before
    with pytest.raises(KeyboardInterrupt):
        ngcrack.save_result(tmp_path / "new.h5", result)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.h5"]


def test_check_writable(tmp_path):
    assert store.check_writable(tmp_path / "x.h5") == tmp_path / "x.h5"
    with pytest.raises(ValueError, match="does not exist"):
        store.check_writable(tmp_path / "missing" / "x.h5")
    with pytest.raises(ValueError, match="is a directory"):
        store.check_writable(tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_the_points_at_vertices_are_the_vertices_of_each_element(result):
    """restore_solution compares the fields at each vertex in every element around it
    (io.results._points_at_vertices, from REFERENCE_CORNERS): x and y there are the vertex's, for
    the triangles and the hp refinement's quadrilaterals of the strip, and every element around
    every vertex is visited."""
    import ngsolve as ngs

    mesh = result.solution["mesh"]
    points = np.asarray(mesh.ngmesh.Coordinates())
    vertex, mp = store._points_at_vertices(mesh, points)
    assert {len(el.vertices) for el in mesh.Elements()} == {3, 4}
    np.testing.assert_allclose(ngs.x(mp).ravel(), points[vertex, 0], rtol=0, atol=1e-14)
    np.testing.assert_allclose(ngs.y(mp).ravel(), points[vertex, 1], rtol=0, atol=1e-14)
    assert len(vertex) == sum(len(el.vertices) for el in mesh.Elements())
