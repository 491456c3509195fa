"""Scene registry: name -> (doc, parameter specs, builder)."""
from dataclasses import dataclass
from pathlib import Path

import yaml

from ..errors import InputError
from . import cavity, decaying_box, forced_box, spinning_box, taylor_green, twin_cam
from .channel import Couette, Poiseuille
from .params import parse_set, resolve, specs_for


@dataclass(frozen=True)
class Scene:
    name: str
    doc: str
    params: list
    build: object
    presets: dict = None  # the scene's own keys of a method preset (method -> keys), see params.resolve


# the validation scenes' sphmix method: Morris' viscosity (2.5.19), which hits nu without a calibration's lattice floor
# (Taylor-Green Re 50, nx 80: the signal form with the lattice calibration decays 4.1 % too fast, Morris' 0.01 %)
VALIDATION_PRESETS = {"sphmix": {"viscosity": "morris"}}

SCENES = {s.name: s for s in [
    Scene(taylor_green.NAME, taylor_green.DOC, taylor_green.PARAMS, taylor_green.build, VALIDATION_PRESETS),
    Scene(Couette.NAME, Couette.DOC, Couette.PARAMS, Couette.build, VALIDATION_PRESETS),
    Scene(Poiseuille.NAME, Poiseuille.DOC, Poiseuille.PARAMS, Poiseuille.build, VALIDATION_PRESETS),
    Scene(cavity.NAME, cavity.DOC, cavity.PARAMS, cavity.build, VALIDATION_PRESETS),
    Scene(decaying_box.NAME, decaying_box.DOC, decaying_box.PARAMS, decaying_box.build, decaying_box.PRESETS),
    Scene(forced_box.NAME, forced_box.DOC, forced_box.PARAMS, forced_box.build, forced_box.PRESETS),
    Scene(spinning_box.NAME, spinning_box.DOC, spinning_box.PARAMS, spinning_box.build),
    Scene(twin_cam.NAME, twin_cam.DOC, twin_cam.PARAMS, twin_cam.build, twin_cam.PRESETS),
]}


def load_scene(scene, overrides):
    """SCENE is a built-in name or a YAML file (`scene: NAME` plus keys). Returns (Scene, resolved params)."""
    values = {}
    name = str(scene)
    if name not in SCENES and (name.endswith((".yaml", ".yml")) or Path(name).is_file()):
        path = Path(name)
        if not path.is_file():
            raise InputError(f"scene file {name} does not exist")
        try:
            doc = yaml.safe_load(path.read_text())
        except yaml.YAMLError as e:
            raise InputError(f"scene file {name} is not valid YAML: {str(e).splitlines()[0]}") from None
        if not isinstance(doc, dict) or "scene" not in doc:
            raise InputError(f"scene file {name} must be a mapping with a 'scene' key naming a built-in scene")
        name = str(doc.pop("scene"))
        values.update(doc)
    if name not in SCENES:
        raise InputError(f"unknown scene '{name}'; built-in scenes: {', '.join(SCENES)}")
    values.update(overrides)
    sc = SCENES[name]
    return sc, resolve(name, sc.params, values, sc.presets)


__all__ = ["SCENES", "Scene", "load_scene", "parse_set", "specs_for"]
