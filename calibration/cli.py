"""`zarm-calibrate`: fit a camera-to-base calibration, draw detection overlays, render synthetic datasets.

    zarm-calibrate fit DIR -o calibration.yaml      detect, fit, write calibration.yaml + calibration.json
                                                    + twin_camera.json (the twin's camera description)
    zarm-calibrate detect DIR [-o DIR/overlays]     overlay images: detected corners, reprojected target
    zarm-calibrate synth OUT --views 15 --target apriltag|charuco --noise-px 0.5
                                                    ground-truth dataset rendered from the Z-Arm twin
Exit status: 0 done, 1 a calibration error (message names the file and the problem), 3 fit done with
warnings under --strict.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from calibration.errors import CalibrationError


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="zarm-calibrate", description="Eye-to-hand camera-to-base calibration.")
    sub = p.add_subparsers(dest="command", required=True)
    f = sub.add_parser("fit", help="fit T_base_camera from a dataset folder")
    f.add_argument("folder", type=Path)
    f.add_argument("-o", "--output", type=Path, default=Path("calibration.yaml"),
                   help="output YAML (a .json beside it) [default: calibration.yaml]")
    f.add_argument("--camera-output", type=Path, default=None,
                   help="the twin's camera file (ZArmEnv(camera=...)) [default: twin_camera.json beside the YAML]")
    f.add_argument("--no-holdout", action="store_true", help="skip the leave-one-out hold-out error")
    f.add_argument("--strict", action="store_true", help="exit with status 3 when the fit has warnings")
    f.add_argument("--robot-noise-mm", type=float, default=0.0,
                   help="robot pose noise per axis [mm]; > 0 models it (a correction per pose) [default: 0]")
    f.add_argument("--robot-noise-deg", type=float, default=0.0, help="robot rotation noise per axis [deg]")
    d = sub.add_parser("detect", help="write overlay images of the detections")
    d.add_argument("folder", type=Path)
    d.add_argument("-o", "--output", type=Path, default=None, help="overlay folder [default: FOLDER/overlays]")
    d.add_argument("--calibration", type=Path, default=None,
                   help="reproject through this calibration instead of each view's own PnP pose")
    s = sub.add_parser("synth", help="render a ground-truth dataset from the Z-Arm S622 twin")
    s.add_argument("output", type=Path)
    s.add_argument("--views", type=int, default=15)
    s.add_argument("--target", choices=("apriltag", "charuco"), default="apriltag")
    s.add_argument("--noise-px", type=float, default=0.5,
                   help="std of a smooth random image displacement per axis [px] (moves each corner ~this much)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--joints-only", action="store_true", help="write j1..j6 only (empty pose columns)")
    s.add_argument("--plan", choices=("grid", "random"), default="grid",
                   help="view plan: grid (five image positions x three depths, tilted 30-45 deg in every "
                        "direction; default) or random (random depth, position and tilt up to 45 deg)")
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of the `zarm-calibrate` console script."""
    args = _parser().parse_args(argv)
    try:
        if args.command == "fit":
            return _fit(args)
        if args.command == "detect":
            return _detect(args)
        return _synth(args)
    except CalibrationError as exc:
        print(f"zarm-calibrate: error: {exc}", file=sys.stderr)
        return 1


def _fit(args: argparse.Namespace) -> int:
    from calibration.output import write_calibration
    from calibration.pipeline import calibrate
    from calibration.solver import FitOptions

    options = FitOptions(holdout=not args.no_holdout, robot_sigma_m=args.robot_noise_mm * 1e-3,
                         robot_sigma_deg=args.robot_noise_deg)
    result, content = calibrate(args.folder, options)
    yaml_path, json_path, camera_path = write_calibration(args.output, content, args.camera_output)
    t = result.T_base_camera[:3, 3]
    print(f"T_base_camera translation [m]: {t[0]:.4f} {t[1]:.4f} {t[2]:.4f}")
    print(f"expected 1-sigma error: {result.sigma_camera_mm:.2f} mm, {result.sigma_camera_deg:.3f} deg")
    print(f"reprojection RMS {result.rms_px:.3f} px, max {result.max_px:.3f} px, hold-out RMS "
          f"{result.holdout_rms_px:.3f} px; views used {result.views_used}/{len(result.views)}")
    print(f"closed-form spread: {result.closed_form_spread_mm:.1f} mm, {result.closed_form_spread_deg:.2f} deg")
    for w in result.warnings:
        print(f"warning: {w}", file=sys.stderr)
    print(f"wrote {yaml_path}, {json_path} and {camera_path}")
    return 3 if (args.strict and result.warnings) else 0


def _detect(args: argparse.Namespace) -> int:
    from calibration.io import read_dataset, read_image, write_image
    from calibration.overlay import draw_overlay
    from calibration.pipeline import detect_dataset
    from calibration.result import load
    from calibration.solver import View, solve_pnp
    from calibration.transforms import invert

    dataset = read_dataset(args.folder)
    out = args.output or (args.folder / "overlays")
    out.mkdir(parents=True, exist_ok=True)
    calib = load(args.calibration) if args.calibration else None
    n_ok = 0
    for d in detect_dataset(dataset):
        T_ct = None
        if calib is not None:
            T_ct = invert(calib.T_base_camera) @ d.T_base_flange @ calib.T_flange_target
        elif d.detection.ok:
            T_ct = solve_pnp(View(d.row.image, d.T_base_flange, d.detection.image_points,
                                  d.detection.object_points), dataset.camera)
        image = read_image(dataset.image_path(d.row), dataset.camera, d.row.row)
        name = Path(d.row.image).stem + "_overlay.png"
        write_image(out / name, draw_overlay(image, d.detection, dataset.target, dataset.camera, T_ct))
        status = f"{len(d.detection.ids)} corners" if d.detection.ok else f"dropped: {d.detection.reason}"
        n_ok += d.detection.ok
        print(f"{d.row.image}: {status}")
    print(f"{n_ok}/{len(dataset.rows)} views usable; overlays in {out}")
    return 0


def _synth(args: argparse.Namespace) -> int:
    os.environ.setdefault("MUJOCO_GL", "egl")
    from calibration.synth import write_synthetic_dataset

    truth = write_synthetic_dataset(args.output, target_kind=args.target, n_views=args.views,
                                    noise_px=args.noise_px, seed=args.seed, joints_only=args.joints_only,
                                    plan=args.plan)
    t = truth["T_base_camera"]["translation_m"]
    print(f"wrote {args.views} views to {args.output}; true camera at {t[0]:.4f} {t[1]:.4f} {t[2]:.4f} m "
          f"(truth.yaml)")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
