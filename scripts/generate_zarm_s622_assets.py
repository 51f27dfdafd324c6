"""Generate the Z-Arm S622 assets: link meshes and inertials, and the arm + gripper model file.

No CAD of the S622 is public, so each link is modelled as the union of the motor housings (cylinders
around its joint axes) and the tube that joins them, in the link's own body frame (the DH frame of
assets/zarm_s622/zarm_s622.xml). Running this script writes `assets/zarm_s622/assets/<link>.stl` and
prints the `<inertial>` element of every link: the mass is the reference mass of the link, spread with
uniform density over the union's volume, so the centre of mass and the inertia tensor follow the shape.

It also writes `assets/zarm_s622/zarm_s622_z_efg_100.xml`, the arm with the Z-EFG-100 gripper at its
flange: the MJCF that `zarm_envs.robots.zarm_s622.build_robot()` composes for the envs, written out as one
file (numbers in their shortest exact form, dm_control's placeholder names of unnamed elements dropped).

Run it from the repository root as a module, so that the checkout's `zarm_envs` composes the model:

    python -m scripts.generate_zarm_s622_assets                 # write meshes and model, print the inertials
    python -m scripts.generate_zarm_s622_assets --model-only    # write only the arm + gripper model
    python -m scripts.generate_zarm_s622_assets --check         # compare with the committed files (exit 1 if stale)

tests/test_zarm.py checks the inertials and tests/test_zarm_s622_z_efg_100.py the model file.
"""

from __future__ import annotations

import argparse
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import trimesh

from zarm_envs._paths import assets_dir
from zarm_envs.atomic_write import write_bytes_atomic, write_text_atomic
from zarm_envs.robots.zarm_s622 import build_robot

ROOT = Path(__file__).resolve().parents[1]
MODEL_DIR = ROOT / "assets" / "zarm_s622"
COMPOSED_MODEL = MODEL_DIR / "zarm_s622_z_efg_100.xml"
"""The arm with its gripper, as the envs compose it."""

# DH parameters of the S622 (shared/reference/zarm-s622.md; see the model README for their status).
D1, A2, A3, D4, D5, D6 = 0.140, 0.280, 0.240, 0.102, 0.102, 0.100

LINK_MASSES = {
    "base": 0.78,
    "shoulder": 2.12,
    "upper_arm": 4.81,
    "forearm": 2.23,
    "wrist1": 1.60,
    "wrist2": 1.60,
    "wrist3": 0.54,
}
"""Link masses [kg] (inferred from the FAIRINO FR3, sum 13.68 kg)."""

_SECTIONS = 48


def _cylinder(radius: float, start: tuple[float, float, float], end: tuple[float, float, float]) -> trimesh.Trimesh:
    """A solid cylinder of `radius` [m] whose axis runs from `start` to `end` [m]."""
    return trimesh.creation.cylinder(radius=radius, segment=np.array([start, end], dtype=float), sections=_SECTIONS)


def link_parts() -> dict[str, list[trimesh.Trimesh]]:
    """The solids of each link, in the link's body frame [m]."""
    return {
        # Frame: the base frame (z up). A foot 150 mm across and the column up to the shoulder housing.
        "base": [_cylinder(0.075, (0, 0, 0), (0, 0, 0.03)), _cylinder(0.060, (0, 0, 0.03), (0, 0, 0.080))],
        # Frame: base frame turned by j1. Column around j1, housing around j2 (which runs along y here).
        "shoulder": [
            _cylinder(0.060, (0, 0, 0.080), (0, 0, D1)),
            _cylinder(0.060, (0, -0.060, D1), (0, 0.060, D1)),
        ],
        # Frame: DH frame 1 (z = j2 axis). Housing at j2, tube along -x, housing at j3.
        "upper_arm": [
            _cylinder(0.055, (0, 0, 0.060), (0, 0, 0.120)),
            _cylinder(0.045, (0, 0, 0.090), (-A2, 0, 0.090)),
            _cylinder(0.048, (-A2, 0, 0.040), (-A2, 0, 0.120)),
        ],
        # Frame: DH frame 2 (z = j3 axis). Tube along -x from the elbow to the j4 housing.
        "forearm": [
            _cylinder(0.036, (0, 0, -0.010), (0, 0, 0.040)),
            _cylinder(0.034, (0, 0, 0.015), (-A3, 0, 0.015)),
            _cylinder(0.040, (-A3, 0, -0.010), (-A3, 0, 0.040)),
        ],
        # Frame: DH frame 3 (z = j4 axis). Column along j4 out to the j5 housing (j5 runs along y).
        "wrist1": [
            _cylinder(0.040, (0, 0, 0.040), (0, 0, D4)),
            _cylinder(0.040, (0, -0.045, D4), (0, 0.045, D4)),
        ],
        # Frame: DH frame 4 (z = j5 axis). Column along j5 out to the j6 housing (j6 runs along y).
        "wrist2": [
            _cylinder(0.040, (0, 0, 0.045), (0, 0, D5)),
            _cylinder(0.040, (0, -0.045, D5), (0, 0.045, D5)),
        ],
        # Frame: DH frame 5 (z = j6 axis). Column to the flange face at z = d6.
        "wrist3": [
            _cylinder(0.038, (0, 0, 0.045), (0, 0, D6 - 0.012)),
            _cylinder(0.032, (0, 0, D6 - 0.012), (0, 0, D6)),
        ],
    }


def link_mesh(name: str) -> trimesh.Trimesh:
    """The watertight union of a link's solids [m, body frame]."""
    parts = link_parts()[name]
    mesh = trimesh.boolean.union(parts) if len(parts) > 1 else parts[0]
    if not mesh.is_watertight:
        raise RuntimeError(f"the union mesh of link {name!r} is not watertight")
    return mesh


def link_inertial(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Centre of mass [m] and full inertia (ixx, iyy, izz, ixy, ixz, iyz) [kg m^2] at the centre of mass."""
    mesh = link_mesh(name)
    mesh.density = LINK_MASSES[name] / mesh.volume
    com = np.asarray(mesh.center_mass)
    inertia = np.asarray(mesh.moment_inertia)  # about the centre of mass, in the body frame
    return com, np.array([inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]])


def inertial_xml(name: str) -> str:
    """The `<inertial>` element of a link, rounded as in the committed XML."""
    com, full = link_inertial(name)
    pos = " ".join(f"{v:.5g}" for v in np.where(np.abs(com) < 1e-9, 0.0, com))
    inertia = " ".join(f"{v:.5g}" for v in np.where(np.abs(full) < 1e-9, 0.0, full))
    return f'<inertial pos="{pos}" mass="{LINK_MASSES[name]}" fullinertia="{inertia}"/>'


def committed_inertials(xml: str) -> dict[str, str]:
    """The `<inertial>` element of each link body as written in the model XML."""
    found = {}
    for name in LINK_MASSES:
        match = re.search(rf'<body name="{name}"[^>]*>\s*(<inertial[^>]*/>)', xml)
        if match:
            found[name] = match.group(1)
    return found


def _shortest_numbers(value: str) -> str:
    """`value` with every number in its shortest exact form ("0.0050000000000000001" -> "0.005"); text as is."""
    try:
        numbers = [float(token) for token in value.split()]
    except ValueError:
        return value
    if not numbers:
        return value
    return " ".join(repr(n).removesuffix(".0") for n in numbers)


def composed_model_xml() -> str:
    """The text of `zarm_s622_z_efg_100.xml`: `build_robot()`'s MJCF, tidied, with the meshes beside it."""
    if assets_dir().resolve() != (ROOT / "assets").resolve():
        raise RuntimeError(
            f"zarm_envs reads its assets from {assets_dir()}, not from this checkout's {ROOT / 'assets'}: "
            "run `python -m scripts.generate_zarm_s622_assets` from the repository root"
        )
    root = ET.fromstring(build_robot().to_xml_string(filename_with_hash=False, precision=17))
    for element in root.iter():
        if "//unnamed_" in element.get("name", ""):
            del element.attrib["name"]  # dm_control's placeholder; the source files leave these unnamed
        for key, value in list(element.attrib.items()):
            element.set(key, _shortest_numbers(value))
    root.find("compiler").set("meshdir", "assets")
    ET.indent(root)
    header = (
        "<!-- Z-Arm S622 with the Z-EFG-100 gripper at its flange (`attachment_site`): the model the envs use.\n"
        "     GENERATED by `python -m scripts.generate_zarm_s622_assets` from zarm_s622.xml and\n"
        "     ../z_efg_100/z_efg_100.xml through zarm_envs.robots.zarm_s622.build_robot(); edit those, not\n"
        "     this file (tests/test_zarm_s622_z_efg_100.py fails when it is stale). The gripper's names carry\n"
        "     the prefix `z_efg_100/`; in the envs every name has the further prefix `zarm_s622/`. -->\n"
    )
    return header + ET.tostring(root, encoding="unicode") + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only compare with the committed files")
    parser.add_argument("--model-only", action="store_true", help="write only the arm + gripper model file")
    args = parser.parse_args()
    composed = composed_model_xml()
    if not args.check:
        write_text_atomic(COMPOSED_MODEL, composed)
        print(f"wrote {COMPOSED_MODEL}")
        if args.model_only:
            return 0
    model_stale = not COMPOSED_MODEL.is_file() or COMPOSED_MODEL.read_text() != composed
    print(f"{COMPOSED_MODEL.name}: {'STALE' if model_stale else 'ok'}")
    xml = (MODEL_DIR / "zarm_s622.xml").read_text() if (MODEL_DIR / "zarm_s622.xml").exists() else ""
    committed = committed_inertials(xml)
    stale = False
    for name in LINK_MASSES:
        line = inertial_xml(name)
        if not args.check:
            (MODEL_DIR / "assets").mkdir(parents=True, exist_ok=True)
            write_bytes_atomic(MODEL_DIR / "assets" / f"{name}.stl", link_mesh(name).export(file_type="stl"))
        status = "ok" if committed.get(name) == line else "STALE"
        stale |= status != "ok"
        print(f"{name:10s} {status:5s} {line}")
    return 1 if (args.check and (stale or model_stale)) else 0


if __name__ == "__main__":
    sys.exit(main())
