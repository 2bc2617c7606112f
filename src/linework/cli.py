"""The ``linework`` command line: parses arguments, calls the core, prints.

A user's mistake (a :class:`~linework.errors.LineworkError`) becomes one line on stderr and exit
code 2, with no traceback and no half-written output file.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

from linework.errors import LineworkError, RenderError

OUTPUT_SUFFIXES = (".svg", ".json", ".png")


def _add_scene_arguments(p):
    p.add_argument(
        "scene", nargs="?", help="scene file (.json) or mesh file; omitted: the demo scene"
    )
    g = p.add_argument_group("scene overrides")
    g.add_argument("--eye", type=float, nargs=3, metavar=("X", "Y", "Z"))
    g.add_argument("--target", type=float, nargs=3, metavar=("X", "Y", "Z"))
    g.add_argument("--up", type=float, nargs=3, metavar=("X", "Y", "Z"))
    g.add_argument("--fov", type=float, help="vertical field of view, degrees")
    g.add_argument("--ortho-scale", type=float, help="orthographic: world units shown vertically")
    g.add_argument("--width", type=int)
    g.add_argument("--height", type=int)
    g.add_argument("--smooth", action=argparse.BooleanOptionalAction, default=None)
    g.add_argument("--crease-angle", type=float, help="degrees (Blender's default 134.43)")
    g.add_argument("--suggestive", action=argparse.BooleanOptionalAction, default=None)
    g.add_argument("--ridges", action=argparse.BooleanOptionalAction, default=None)
    g.add_argument("--material-boundaries", action=argparse.BooleanOptionalAction, default=None)
    g.add_argument("--intersections", action=argparse.BooleanOptionalAction, default=None)
    g.add_argument("--kr-epsilon", type=float)
    g.add_argument("--sphere-radius", type=float)
    g.add_argument("--culling", action=argparse.BooleanOptionalAction, default=None)


def _overrides(args):
    keys = [
        "eye", "target", "up", "fov", "ortho_scale", "width", "height", "smooth",
        "crease_angle", "suggestive", "ridges", "material_boundaries", "intersections",
        "kr_epsilon", "sphere_radius", "culling",
    ]  # fmt: skip
    return {k: getattr(args, k) for k in keys}


def build_parser():
    parser = argparse.ArgumentParser(
        prog="linework",
        description="Programmable line drawing from 3D models.",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    vm = sub.add_parser("viewmap", help="build the view map and report on it")
    _add_scene_arguments(vm)
    vm.add_argument("-o", "--output", help="write the view map as .svg or .json")
    vm.add_argument("--json", action="store_true", help="print the report as one JSON object")
    vm.add_argument("--timings", action="store_true", help="print the time of each stage")
    vm.add_argument("--maps", action="store_true", help="also build the auxiliary maps (timed)")

    render = sub.add_parser("render", help="draw the scene with style modules")
    _add_scene_arguments(render)
    render.add_argument(
        "-s", "--style", action="append", default=[], metavar="STYLE.py",
        help="a style module (Blender Freestyle's API); repeat for layers, run in order",
    )  # fmt: skip
    render.add_argument("-o", "--output", default="linework.svg", help=".svg, .png, .pdf or .json")
    render.add_argument("--seed", type=int, default=0, help="seed of every random choice")
    render.add_argument("--timings", action="store_true", help="print the time of each stage")
    render.add_argument(
        "--scale", type=float, default=1.0,
        help="output pixels (PNG) or points (PDF) per drawing pixel (default 1)",
    )  # fmt: skip
    render.add_argument(
        "--svg-centerlines", action="store_true",
        help="SVG for pen plotters: centre lines with a stroke width, merged and ordered",
    )  # fmt: skip
    render.add_argument(
        "--paper", metavar="NAME|FILE",
        help="paper texture over the finished drawing: paper, rough_paper or an image file",
    )  # fmt: skip
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "viewmap":
            return _viewmap(args)
        if args.command == "render":
            return _render(args)
    except LineworkError as exc:
        print(f"linework: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("linework: interrupted", file=sys.stderr)
        return 130
    return 0


def _check_output(path, allowed):
    if path is None:
        return
    if not path.lower().endswith(allowed):
        raise RenderError(f"{path}: unknown output format (expected {', '.join(allowed)})")
    from linework.atomic import check_output_path

    check_output_path(path)


def _build(args):
    from linework.scene.load import load_scene
    from linework.viewmap.build import build_viewmap

    scene = load_scene(args.scene, _overrides(args))
    return build_viewmap(scene)


def _viewmap(args):
    from linework.atomic import write_atomic
    from linework.viewmap.export import viewmap_to_dict, viewmap_to_svg

    _check_output(args.output, (".svg", ".json"))
    vm = _build(args)
    if args.maps:
        t0 = time.perf_counter()
        vm.maps.build_all()
        vm.timings["maps"] = time.perf_counter() - t0
    if args.output:
        if args.output.lower().endswith(".json"):
            write_atomic(args.output, json.dumps(viewmap_to_dict(vm)))
        else:
            write_atomic(args.output, viewmap_to_svg(vm))
    report = vm.counts()
    report["timings"] = {k: round(v, 6) for k, v in vm.timings.items()}
    if args.json:
        print(json.dumps(report))
        return 0
    _print_report(report, args.timings, vm.scene.source)
    if args.output:
        print(f"wrote {args.output}")
    return 0


def _print_report(report, timings, source):
    from rich.console import Console
    from rich.table import Table

    console = Console()
    t = Table(title=f"view map of {source}", show_header=False)
    for key in (
        "svertices",
        "fedges",
        "viewedges",
        "viewvertices",
        "tvertices",
        "nontvertices",
        "cusps",
    ):
        t.add_row(key, str(report[key]))
    t.add_row("natures", ", ".join(f"{k.lower()} {v}" for k, v in report["natures"].items()))
    t.add_row("QI histogram", ", ".join(f"{k}: {v}" for k, v in report["qi_histogram"].items()))
    if timings:
        for k, v in report["timings"].items():
            t.add_row(f"time {k}", f"{v:.3f} s")
    console.print(t)


def _render(args):
    from linework.atomic import write_atomic
    from linework.marks.drawing import drawing_from_layers
    from linework.marks.files import drawing_bytes
    from linework.style.runner import run_style_modules

    _check_output(args.output, (".svg", ".json", ".png", ".pdf"))
    if not args.scale > 0 or args.scale != args.scale or args.scale == float("inf"):
        raise RenderError(f"--scale must be a positive number, not {args.scale}")
    from linework.skeletal.document import is_document, render_document_file

    if is_document(args.scene):  # a skeletal-stroke document: its "definitions" key tells
        print(render_document_file(args.scene, args.output, scale=args.scale, paper=args.paper,
                                   centerlines=args.svg_centerlines))  # fmt: skip
        return 0
    from linework.marks.files import is_drawing_file, load_drawing

    if is_drawing_file(args.scene):  # a Drawing's JSON (as -o x.json writes): drawn again
        drawing = load_drawing(args.scene)
        write_atomic(args.output, drawing_bytes(drawing, args.output, scale=args.scale,
                                                paper=args.paper,
                                                centerlines=args.svg_centerlines))  # fmt: skip
        print(f"wrote {args.output} ({drawing.n_strokes} strokes, {drawing.n_shapes} shapes in "
              f"{len(drawing.layers)} layers)")  # fmt: skip
        return 0
    if args.paper is not None:  # an unknown or unreadable paper fails before the work
        from linework.marks.textures import load_paper

        load_paper(args.paper)
    styles = args.style or [_default_style()]
    vm = _build(args)
    layers, vm.timings["style"] = run_style_modules(vm, styles, seed=args.seed)
    drawing = drawing_from_layers(vm.width, vm.height, layers)
    out = args.output
    t0 = time.perf_counter()
    # every renderer returns the whole file's bytes or text, then it is written at once
    data = drawing_bytes(drawing, out, scale=args.scale, paper=args.paper,
                         centerlines=args.svg_centerlines)  # fmt: skip
    vm.timings["render"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    write_atomic(out, data)
    vm.timings["write"] = time.perf_counter() - t0
    if args.timings:
        for k, v in vm.timings.items():
            print(f"{k:>10}: {v:.3f} s")
    print(f"wrote {out} ({drawing.n_strokes} strokes in {len(drawing.layers)} layers)")
    return 0


def _default_style():
    from pathlib import Path

    return str(Path(__file__).resolve().parent / "style" / "default_style.py")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
