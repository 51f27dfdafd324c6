"""Calibration accuracy: our joint reprojection fit vs every OpenCV closed form, on the same seeded data.

    python -m benchmarks.calibration.accuracy [--trials 100] [--images] [--out docs/calibration_accuracy.md]

Each trial (seed 2000 + k): a random eye-to-hand setup (`calibration.simulate.random_mounts`: camera about
0.9 m from the Z-Arm workspace, 640x480, f = 600 px, no distortion) and 15 flange poses from one of two view
geometries, used identically for every method:
- "view plan" (`calibration.simulate.planned_scenario`): the documented plan a user is told to follow: the
  target centre at five image positions (centre and near the four image corners) x three depths
  (0.7 / 0.9 / 1.1 m), each view tilted 30-45 deg from facing the camera about a different in-plane axis
  (every direction once) and spun over -90..+90 deg about its normal; every pose reachable by the Z-Arm
  S622 twin (inverse kinematics within joint limits) with the target above the table, else retried nearer
  the middle of the plan.
- "random views" (`calibration.simulate.random_scenario`, the geometry of earlier runs): depth uniform in
  0.7-1.1 m, image position uniform over the central 70 %, tilt uniform over the 45 deg disc, spin +-90 deg;
  no reachability check.
Every corner is projected with Gaussian noise of 0.5 px per coordinate, optionally robot pose noise
(0.5 mm per axis, 0.05 deg per rotation axis) on the recorded flange poses; there "ours + pose-noise model"
also gives the fit that noise level (FitOptions.robot_sigma_m / robot_sigma_deg, CLI --robot-noise-mm /
--robot-noise-deg). The closed forms get the same per-view PnP (IPPE + LM) poses our solver starts from,
called the eye-to-hand way round (see calibration/closed_form.py). Error of T_base_camera: distance between
camera positions [mm] and rotation angle [deg].

"Cramer-Rao bound" (`calibration.bounds`): the error distribution of an efficient unbiased estimator on the
same trials, from the Fisher information of the full model (0.5 px corners; per-view flange poses as
nuisance parameters with the robot pose noise as prior; 12 shared parameters), sampled from each trial's
bound. "best closed form / bound" is the largest median ratio any unbiased estimator could reach over the
best closed form; "ours RMS / bound RMS" is our efficiency (1.0 = at the bound). A diagnostic row gives the
best closed form when fed the *true* target poses (with the same recorded flange poses): it checks that the
closed forms are called the right way round, and shows that their error comes from the per-view PnP.

Exit 1 if ours (the better of our rows) is not >= 10x more accurate (median translation) than the best
closed form in every row of the view-plan geometry.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import cv2
import numpy as np

from calibration.bounds import camera_error_samples, crlb_covariance
from calibration.closed_form import ALL_METHODS, closed_form
from calibration.errors import SolverError
from calibration.kinematics import solve_flange_ik
from calibration.problem import View
from calibration.simulate import DEFAULT_CAMERA, Scenario, corner_views, planned_scenario, random_scenario
from calibration.solver import FitOptions, fit, solve_pnp
from calibration.targets import AprilTagTarget, CharucoTarget
from calibration.transforms import invert, transform_error
from zarm_envs.atomic_write import write_text_atomic
from zarm_envs.twin import ForwardKinematics

TARGETS = {
    "AprilTag tag36h11, 80 mm": AprilTagTarget("tag36h11", 0, 0.08),
    "ChArUco 5x4, 40 mm squares (12 corners)": CharucoTarget((5, 4), 0.04, 0.03, "DICT_4X4_50"),
    "ChArUco 5x4, 30 mm squares (12 corners)": CharucoTarget((5, 4), 0.03, 0.022, "DICT_4X4_50"),
}
CONDITIONS = {
    "0.5 px": (0.0, 0.0),
    "0.5 px + robot 0.5 mm / 0.05 deg": (0.5e-3, np.radians(0.05)),
}
_FK = None


def _reachable(T_base_flange: np.ndarray) -> bool:
    global _FK
    if _FK is None:
        _FK = ForwardKinematics()
    return solve_flange_ik(_FK, T_base_flange, tries=4) is not None


def scenario_for(geometry: str, rng: np.random.Generator, target, camera) -> Scenario:
    if geometry == "view plan":
        return planned_scenario(rng, target, camera, n_views=15, distance_m=0.9, reachable=_reachable)
    return random_scenario(rng, target, camera, n_views=15, distance_m=0.9)


GEOMETRIES = ("view plan", "random views")
_CACHE: dict = {}


def _scenario(geometry: str, tname: str, target, k: int) -> tuple[Scenario, dict]:
    """The trial's scenario and the generator state after drawing it (the same for both noise conditions)."""
    key = (geometry, tname, k)
    if key not in _CACHE:
        rng = np.random.default_rng(2000 + k)
        _CACHE[key] = (scenario_for(geometry, rng, target, DEFAULT_CAMERA), rng.bit_generator.state)
    return _CACHE[key]


def run(trials: int, geometries: tuple[str, ...] = GEOMETRIES) -> tuple[list[str], bool, list[str]]:
    lines, ok, summary = [], True, []
    lines.append(f"{trials} seeded trials per row (seeds 2000..{2000 + trials - 1}), 15 views, camera ~0.9 m, "
                 "640x480, f = 600 px. Error of T_base_camera: median / p95.\n")
    for geometry in geometries:
        lines.append(f"\n#### Geometry: {geometry}\n")
        lines.append("| target | noise | method | translation median [mm] | p95 [mm] | rotation median [deg] | p95 [deg] |")
        lines.append("|---|---|---|---|---|---|---|")
        for tname, target in TARGETS.items():
            for cname, (pose_m, pose_rad) in CONDITIONS.items():
                ours = ("ours", "ours + pose-noise model") if pose_m else ("ours",)
                errs: dict[str, list[tuple[float, float]]] = {m: [] for m in (*ours, *ALL_METHODS)}
                bounds = []
                for k in range(trials):
                    scenario, state = _scenario(geometry, tname, target, k)
                    rng = np.random.default_rng()
                    rng.bit_generator.state = state
                    views = corner_views(rng, scenario, target, DEFAULT_CAMERA, noise_px=0.5, pose_noise_m=pose_m,
                                         pose_noise_rad=pose_rad)
                    exact = [View(v.name, T, v.image_points, v.object_points)
                             for v, T in zip(views, scenario.T_base_flange)]
                    bounds.append(crlb_covariance(exact, DEFAULT_CAMERA, scenario.T_base_camera,
                                                  scenario.T_flange_target, 0.5, pose_m, pose_rad))
                    result = fit(views, DEFAULT_CAMERA, FitOptions(holdout=False))
                    e = transform_error(result.T_base_camera, scenario.T_base_camera)
                    errs["ours"].append((e[0] * 1e3, np.degrees(e[1])))
                    if pose_m:
                        modelled = FitOptions(holdout=False, robot_sigma_m=pose_m, robot_sigma_deg=np.degrees(pose_rad))
                        e = transform_error(fit(views, DEFAULT_CAMERA, modelled).T_base_camera, scenario.T_base_camera)
                        errs["ours + pose-noise model"].append((e[0] * 1e3, np.degrees(e[1])))
                    T_ct = [solve_pnp(v, DEFAULT_CAMERA) for v in views]
                    T_bf = [v.T_base_flange for v in views]
                    T_ct_true = [invert(scenario.T_base_camera) @ T @ scenario.T_flange_target
                                 for T in scenario.T_base_flange]
                    for m in ALL_METHODS:
                        for key, poses in ((m, T_ct), (f"{m} fed the true T_camera_target", T_ct_true)):
                            try:
                                T_bc, _ = closed_form(m, T_bf, poses)
                                e = transform_error(T_bc, scenario.T_base_camera)
                                errs.setdefault(key, []).append((e[0] * 1e3, np.degrees(e[1])))
                            except (cv2.error, SolverError):  # a failed closed form counts as infinitely wrong
                                errs.setdefault(key, []).append((np.inf, np.inf))
                stats = {m: (np.median(np.asarray(v), axis=0), np.percentile(np.asarray(v), 95, axis=0))
                         for m, v in errs.items()}
                bt, br = camera_error_samples(bounds, np.random.default_rng(7))
                stats["bound"] = (np.array([np.median(bt), np.median(br)]),
                                  np.array([np.percentile(bt, 95), np.percentile(br, 95)]))
                bound_rms = (np.sqrt(np.mean([np.trace(C[3:6, 3:6]) for C in bounds])) * 1e3,
                             np.degrees(np.sqrt(np.mean([np.trace(C[0:3, 0:3]) for C in bounds]))))
                best = min(ALL_METHODS, key=lambda m: stats[m][0][0])
                best_r = min(stats[c][0][1] for c in ALL_METHODS)
                for m in (*ours, *ALL_METHODS, "bound"):
                    med, p95 = stats[m]
                    label = (f"**{m}**" if m in ours else "Cramer-Rao bound (efficient estimator)" if m == "bound"
                             else f"{m} (best closed form)" if m == best else m)
                    lines.append(f"| {tname} | {cname} | {label} | {med[0]:.2f} | {p95[0]:.2f} | {med[1]:.3f} | "
                                 f"{p95[1]:.3f} |")
                fed = min((m for m in stats if m.endswith("fed the true T_camera_target")), key=lambda m: stats[m][0][0])
                med, p95 = stats[fed]
                lines.append(f"| {tname} | {cname} | {fed} (diagnostic: the closed forms' input convention is right, "
                             f"their error comes from the per-view PnP) | {med[0]:.2f} | {p95[0]:.2f} | {med[1]:.3f} | "
                             f"{p95[1]:.3f} |")
                for m in ours:
                    ratio_t = stats[best][0][0] / stats[m][0][0]
                    ratio_r = best_r / stats[m][0][1]
                    lines.append(f"| {tname} | {cname} | ratio best closed form / {m} (median) | {ratio_t:.1f}x | | "
                                 f"{ratio_r:.1f}x | |")
                lines.append(f"| {tname} | {cname} | ratio best closed form / bound (median; the most any estimator "
                             f"can reach) | {stats[best][0][0] / stats['bound'][0][0]:.1f}x | | "
                             f"{best_r / stats['bound'][0][1]:.1f}x | |")
                for m in ours:
                    a = np.asarray(errs[m])
                    eff_t = np.sqrt(np.mean(a[:, 0] ** 2)) / bound_rms[0]
                    eff_r = np.sqrt(np.mean(a[:, 1] ** 2)) / bound_rms[1]
                    lines.append(f"| {tname} | {cname} | {m} RMS / bound RMS | {eff_t:.2f} | | {eff_r:.2f} | |")
                best_ours = min(ours, key=lambda m: stats[m][0][0])
                row_ok = stats[best][0][0] / stats[best_ours][0][0] >= 10.0
                summary.append(f"{geometry} | {tname} | {cname}: ours ({best_ours}) {stats[best_ours][0][0]:.2f} mm, "
                               f"bound {stats['bound'][0][0]:.2f} mm, best closed form {best} {stats[best][0][0]:.2f} mm;"
                               f" ratio {stats[best][0][0] / stats[best_ours][0][0]:.1f}x (t) "
                               f"{best_r / stats[best_ours][0][1]:.1f}x (r); ceiling "
                               f"{stats[best][0][0] / stats['bound'][0][0]:.1f}x (t)")
                if geometry == GEOMETRIES[0]:
                    ok &= row_ok
    return lines, ok, summary


def run_images(trials: int) -> list[str]:
    """Same comparison on images: homography renders (calibration.warp: supersampled, blur 0.5 px, grey noise 2)
    of the target, detected with the package's detectors; mild lens distortion (k1 = -0.1, k2 = 0.05)."""
    from calibration.camera import CameraIntrinsics
    from calibration.detection import Detector
    from calibration.solver import View
    from calibration.transforms import invert
    from calibration.warp import render_target

    camera = CameraIntrinsics(640, 480, DEFAULT_CAMERA.K, np.array([-0.1, 0.05, 0.0, 0.0, 0.0]))
    intro = (f"\n#### Images\n\n{trials} trials per row (seeds 3000..{3000 + trials - 1}), geometry {GEOMETRIES[0]!r}, "
             "15 views rendered by homography "
             "(supersampled, blur 0.5 px, grey noise 2 levels), lens distortion k1 = -0.1, k2 = 0.05, corners from "
             "the package's detectors (pupil-apriltags - 0.5 px; OpenCV CharucoDetector). No robot pose noise. "
             "Detected corners here are far less noisy than 0.5 px; informational, not part of the 10x check.\n")
    lines = [intro,
             "| target | method | translation median [mm] | p95 [mm] | rotation median [deg] | p95 [deg] |",
             "|---|---|---|---|---|---|"]
    for tname, target in list(TARGETS.items())[:2]:
        detector = Detector(target, camera.K, camera.D)
        texture = target.texture()
        errs: dict[str, list[tuple[float, float]]] = {m: [] for m in ("ours", *ALL_METHODS)}
        for k in range(trials):
            rng = np.random.default_rng(3000 + k)
            scenario = scenario_for(GEOMETRIES[0], rng, target, camera)
            views = []
            for i, T_bf in enumerate(scenario.T_base_flange):
                T_ct = invert(scenario.T_base_camera) @ T_bf @ scenario.T_flange_target
                d = detector.detect(render_target(texture, T_ct, camera, rng=rng))
                if d.ok:
                    views.append(View(f"view{i:02d}", T_bf, d.image_points, d.object_points))
            result = fit(views, camera, FitOptions(holdout=False))
            e = transform_error(result.T_base_camera, scenario.T_base_camera)
            errs["ours"].append((e[0] * 1e3, np.degrees(e[1])))
            T_ct_est = [solve_pnp(v, camera) for v in views]
            for m in ALL_METHODS:
                try:
                    e = transform_error(closed_form(m, [v.T_base_flange for v in views], T_ct_est)[0],
                                        scenario.T_base_camera)
                    errs[m].append((e[0] * 1e3, np.degrees(e[1])))
                except (cv2.error, SolverError):
                    errs[m].append((np.inf, np.inf))
        stats = {m: (np.median(np.asarray(v), axis=0), np.percentile(np.asarray(v), 95, axis=0))
                 for m, v in errs.items()}
        best = min(ALL_METHODS, key=lambda m: stats[m][0][0])
        for m in ("ours", *ALL_METHODS):
            med, p95 = stats[m]
            label = "**ours**" if m == "ours" else (f"{m} (best closed form)" if m == best else m)
            lines.append(f"| {tname} | {label} | {med[0]:.2f} | {p95[0]:.2f} | {med[1]:.3f} | {p95[1]:.3f} |")
        lines.append(f"| {tname} | ratio best closed form / ours (median) | {stats[best][0][0] / stats['ours'][0][0]:.1f}x "
                     f"| | {min(stats[c][0][1] for c in ALL_METHODS) / stats['ours'][0][1]:.1f}x | |")
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=100)
    parser.add_argument("--out", type=Path, default=None, help="also write the table to this file")
    parser.add_argument("--images", action="store_true",
                        help="also run the comparison on rendered images through the detectors")
    args = parser.parse_args()
    t0 = time.time()
    lines, ok, summary = run(args.trials)
    if args.images:
        lines += run_images(args.trials)
    lines.append("\nSummary (median translation; ratio = best closed form / ours; ceiling = best closed form / bound):\n")
    lines += [f"- {line}" for line in summary]
    lines.append(f"\n({time.time() - t0:.0f} s; command: python -m benchmarks.calibration.accuracy "
                 f"--trials {args.trials}{' --images' if args.images else ''}; target >= 10x: "
                 f"{'met' if ok else 'NOT met'} in every row of the {GEOMETRIES[0]!r} geometry)")
    text = "\n".join(lines)
    print(text)
    if args.out:
        write_text_atomic(args.out, text + "\n")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
