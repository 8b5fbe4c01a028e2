"""Make docs/images/paraview_warp.png: a .vtu file that ngcrack writes, opened and drawn by
ParaView itself (Warp By Vector of u, glyphs of u, coloured by mu).

    OPENBLAS_NUM_THREADS=1 python docs/make_paraview_figure.py          # needs pvpython, xvfb-run

With a normal Python (ngcrack installed) it solves the strip at Pe = 10, writes the VTK file,
and runs this same file under ParaView's ``pvpython`` (through ``xvfb-run`` when there is no
display) with ``--render VTU PNG``.  It checks on the way that ParaView reads ``u`` as a
3-component array, which is what Warp By Vector and Glyph need.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

OUT = Path(__file__).resolve().parent / "images" / "paraview_warp.png"


def render(vtu: str, png: str) -> None:  # runs inside pvpython
    from paraview import simple as pv

    reader = pv.XMLUnstructuredGridReader(FileName=[vtu])
    reader.UpdatePipeline()
    info = reader.PointData["u"]
    if info.GetNumberOfComponents() != 3:
        raise SystemExit(f"u has {info.GetNumberOfComponents()} components in ParaView, not 3")
    clip = pv.Clip(Input=reader, ClipType="Box")  # the part of the half strip near the tip
    clip.ClipType.Position = [-1.4, -0.01, -1.0]
    clip.ClipType.Length = [2.8, 1.02, 2.0]
    clip.Invert = 1
    warp = pv.WarpByVector(Input=clip, Vectors=["POINTS", "u"], ScaleFactor=0.15)
    view = pv.CreateView("RenderView")
    view.ViewSize = [1400, 700]
    view.Background = [1, 1, 1]
    view.OrientationAxesVisibility = 0
    try:  # ParaView >= 5.10 keeps the background in a palette unless told otherwise
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    shown = pv.Show(warp, view)
    pv.ColorBy(shown, ("POINTS", "mu"))
    lut = pv.GetColorTransferFunction("mu")
    lut.ApplyPreset("Cool to Warm", True)
    shown.SetScalarBarVisibility(view, True)
    bar = pv.GetScalarBar(lut, view)
    bar.Title = "mu / (Omega G eps)"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.TitleFontSize = 22
    bar.LabelFontSize = 20
    bar.ScalarBarLength = 0.6
    glyph = pv.Glyph(Input=warp, GlyphType="Arrow")
    glyph.OrientationArray = ["POINTS", "u"]
    glyph.ScaleArray = ["POINTS", "No scale array"]
    glyph.ScaleFactor = 0.09
    glyph.GlyphMode = "Every Nth Point"
    glyph.Stride = 25
    g = pv.Show(glyph, view)
    pv.ColorBy(g, None)
    g.AmbientColor = g.DiffuseColor = [0.1, 0.1, 0.1]
    text = pv.Text(Text="ngcrack export_vtk, Pe = 10, immersed: Warp By Vector (u, x0.15), Glyph (u), colour mu")
    t = pv.Show(text, view)
    t.Color = [0, 0, 0]
    t.FontSize = 26
    t.WindowLocation = "Upper Center"
    pv.Render(view)  # the first render resets the camera: set it afterwards
    view.CameraPosition = [0.15, 0.5, 5.0]
    view.CameraFocalPoint = [0.15, 0.5, 0.0]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelProjection = 1
    view.CameraParallelScale = 0.95
    pv.Render(view)
    pv.SaveScreenshot(png, view, ImageResolution=[1400, 700])


def main() -> None:
    import ngcrack as nc

    pvpython = shutil.which("pvpython")
    if pvpython is None:
        raise SystemExit("pvpython not found (Debian: apt-get install paraview)")
    result = nc.solve(nc.StripProblem(peclet=10.0, faces="immersed"), nc.Discretization(order=3))
    with tempfile.TemporaryDirectory() as tmp:
        vtu = nc.export_vtk(result, Path(tmp) / "pe10")
        cmd = [pvpython, "--force-offscreen-rendering", __file__, "--render", str(vtu), str(OUT)]
        if not os.environ.get("DISPLAY") and shutil.which("xvfb-run"):
            cmd = ["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24"] + cmd
        OUT.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run(cmd, check=True)
    print(OUT)


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "--render":
        render(sys.argv[2], sys.argv[3])
    else:
        main()
