"""Parse what matters, report the rest: a pre-pass over a model file's XML before Drake's parser.

A stock arm file (a ROS URDF, a MuJoCo Menagerie MJCF, an SDFormat model) holds elements that
do not change this plant's dynamics (no contact is simulated, the integrator is ffsm's) and
that Drake's strict parser refuses one at a time. :func:`clean_file` walks the file (and the
files it includes) once and sorts every such element into one of three lists:

* **dropped**, under one heading per kind (:data:`DROPPED`): removed from the text Drake
  parses, because they do not change the motion of a continuous, contact-free plant;
* **modelled** (:data:`MODELLED`): kept, or rewritten into what Drake models (joint damping,
  armature and reflected inertia, MJCF servo actuators as torque actuators on their joint,
  with their gear);
* **refused**: elements that change the dynamics and that ffsm cannot model (nonzero
  Coulomb friction, springs, equality constraints, tendons, mimic joints that are not held
  still by ``model.lock``, actuators on tendons or sites, MJCF ``<attach>``), every one of a
  file named in one :class:`~ffsm.models.errors.ParameterError`.

The cleaned text is written to a temporary folder, its relative mesh paths and includes made
absolute, and parsed by Drake's ``Parser`` strictly (a warning is still an error).
``model.strict: true`` skips the pre-pass (the file exactly as written).
"""

from __future__ import annotations

import dataclasses as dc
import os
import xml.etree.ElementTree as ET
from pathlib import Path

from ffsm.models.errors import ParameterError
from ffsm.models.meshes import stl_as_obj

ET.register_namespace("drake", "http://drake.mit.edu")

#: the headings of dropped elements, in the order the report lists them
DROPPED = (
    "collision geometry",
    "safety controllers",
    "calibrations",
    "zero joint friction",
    "transmission hardware details",
    "Gazebo extensions",
    "MJCF simulator options",
    "lights",
    "cameras",
    "sites",
    "keyframes",
    "sensors",
    "contact settings",
    "meshes Drake's MJCF parser cannot read",
    "world geometry",
    "textures",
    "mimic joints (held by model.lock)",
    "equality constraints (their joints held by model.lock)",
    "tendons (their joints held by model.lock)",
    "actuators of held joints",
    "welds to the world (replaced by the mount)",
    "other elements",
)
#: the headings of modelled elements
MODELLED = (
    "joint damping",
    "armature (reflected rotor inertia)",
    "servo actuators as torque actuators",
    "actuators added by ffsm",
    "locked joints",
    "STL meshes read as OBJ",
)

MJCF_DROP = {
    "option": "MJCF simulator options",
    "size": "MJCF simulator options",
    "visual": "other elements",
    "statistic": "other elements",
    "keyframe": "keyframes",
    "sensor": "sensors",
    "contact": "contact settings",
    "custom": "other elements",
    "extension": "other elements",
}
MJCF_SERVOS = ("general", "position", "velocity", "intvelocity")
MJCF_REFUSED_ACTUATORS = ("damper", "cylinder", "muscle", "adhesion", "plugin")
MJCF_MESH_FORMATS = (".obj",)


@dc.dataclass
class ModelReport:
    """What the pre-pass did with a model's elements: ``dropped`` and ``modelled`` map a
    heading to its entries, ``refused`` lists the problems (a model with any is refused)."""

    dropped: dict = dc.field(default_factory=dict)
    modelled: dict = dc.field(default_factory=dict)
    refused: list = dc.field(default_factory=list)

    def drop(self, heading: str, entry: str) -> None:
        self.dropped.setdefault(heading, []).append(entry)

    def model(self, heading: str, entry: str) -> None:
        self.modelled.setdefault(heading, []).append(entry)

    def entries(self) -> int:
        return sum(map(len, self.dropped.values())) + sum(map(len, self.modelled.values())) + len(self.refused)

    def merge(self, other: ModelReport) -> None:
        for k, v in other.dropped.items():
            self.dropped.setdefault(k, []).extend(v)
        for k, v in other.modelled.items():
            self.modelled.setdefault(k, []).extend(v)
        self.refused.extend(other.refused)

    def as_dict(self) -> dict:
        order = {h: i for i, h in enumerate(DROPPED + MODELLED)}

        def ordered(d):
            return {k: list(d[k]) for k in sorted(d, key=lambda k: order.get(k, len(order)))}

        return {"dropped": ordered(self.dropped), "modelled": ordered(self.modelled), "refused": list(self.refused)}

    def raise_refused(self, field: str, url: str) -> None:
        """One ParameterError naming every refused element, when there is any."""
        if self.refused:
            k = len(self.refused)
            what = f"{k} elements that change" if k > 1 else "1 element that changes"
            raise ParameterError(field, f"{what} the dynamics cannot be modelled: " + "; ".join(self.refused), url)


def _num(text, default=0.0) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        return default


def _nums(text) -> list[float]:
    return [_num(v) for v in (text or "").split()]


def _units(prismatic: bool) -> tuple[str, str]:
    """The units of a joint's damping and armature."""
    return ("N s/m", "kg") if prismatic else ("N m s/rad", "kg m^2")


def _absolute(ref: str, folder: Path) -> str:
    """A relative file reference made absolute (URIs and absolute paths unchanged)."""
    if not ref or "://" in ref or os.path.isabs(ref):
        return ref
    return str((folder / ref).resolve())


class _Cleaner:
    """One walk over a file and the files it includes (``locked``: names as the robot names
    them; ``prefix``: what the robot puts before this file's names)."""

    def __init__(self, workdir: Path, locked, report: ModelReport):
        self.workdir, self.locked, self.report = workdir, set(locked), report
        self.count = 0
        self.origin = {}  # cleaned copy -> (the file, whether the pre-pass changed it)

    def out_path(self, path: Path) -> Path:
        self.count += 1
        return self.workdir / f"{self.count}_{path.name}"

    # ------------------------------------------------------------------ files
    def clean(self, path: Path, prefix: str = "", included: bool = False) -> Path:
        try:  # comments kept, so that the copy's line numbers are the file's where nothing was removed
            tree = ET.parse(path, ET.XMLParser(target=ET.TreeBuilder(insert_comments=True)))
        except (ET.ParseError, OSError):
            return path  # Drake's parser says what is wrong with it
        root = tree.getroot()
        handler = {"robot": self.urdf, "sdf": self.sdf, "mujoco": self.mjcf}.get(root.tag)
        if handler is None:
            return path
        before = self.report.entries()
        if included and root.tag == "robot":  # the including model welds it: its own weld to the world goes
            self.unweld_urdf(root, prefix)
        handler(root, path.parent, prefix, path)
        out = self.out_path(path)
        out.write_text(_head(path, root.tag) + ET.tostring(root, encoding="unicode") + "\n", encoding="utf-8")
        self.origin[str(out)] = (str(path), self.report.entries() != before)
        return out

    # ------------------------------------------------------------------ URDF
    def unweld_urdf(self, root, prefix: str) -> None:
        """A URDF included by an SDFormat model: its ``world`` link and the welds to it removed
        (Drake cannot scope them inside the including model, which places the arm itself)."""
        for joint in list(root.findall("joint")):
            parent = joint.find("parent")
            if parent is not None and parent.get("link") == "world":
                if joint.get("type") != "fixed":
                    self.report.refused.append(
                        f"joint {prefix + joint.get('name', '')!r} ({joint.get('type')}) "
                        "joins the arm to the world: an included arm is fixed-base"
                    )
                    continue
                self.report.drop("welds to the world (replaced by the mount)", prefix + joint.get("name", ""))
                root.remove(joint)
        for link in list(root.findall("link")):
            if link.get("name") == "world":
                root.remove(link)

    def urdf(self, root, folder: Path, prefix: str, path: Path) -> None:
        r = self.report
        for child in list(root):
            if child.tag == "gazebo":
                r.drop("Gazebo extensions", prefix + (child.get("reference") or root.get("name", "robot")))
                root.remove(child)
            elif (
                isinstance(child.tag, str)
                and child.tag not in ("link", "joint", "transmission", "material")
                and not child.tag.startswith("{")
            ):
                r.drop("other elements", f"<{child.tag}> in {path.name}")
                root.remove(child)
        for link in root.iter("link"):
            for col in link.findall("collision"):
                mesh = col.find("geometry/mesh")
                r.drop(
                    "collision geometry",
                    prefix
                    + link.get("name", "")
                    + (f" (mesh {Path(mesh.get('filename', '')).name})" if mesh is not None else ""),
                )
                link.remove(col)
            for mesh in link.iter("mesh"):
                mesh.set("filename", _absolute(mesh.get("filename", ""), folder))
        for joint in root.iter("joint"):
            name = prefix + joint.get("name", "")
            for tag, heading in (("safety_controller", "safety controllers"), ("calibration", "calibrations")):
                for el in joint.findall(tag):
                    r.drop(heading, name)
                    joint.remove(el)
            dyn = joint.find("dynamics")
            if dyn is not None:
                if "friction" in dyn.attrib:
                    friction = _num(dyn.get("friction"))
                    if friction != 0.0:
                        r.refused.append(
                            f"joint {name!r} has Coulomb friction {friction:g} (the continuous plant "
                            "models no friction: set it to 0 in a copy of the file, or model.strict)"
                        )
                    else:
                        r.drop("zero joint friction", name)
                    del dyn.attrib["friction"]
                if _num(dyn.get("damping")) != 0.0:
                    r.model(
                        "joint damping",
                        f"{name}: {_num(dyn.get('damping')):g} " + _units(joint.get("type") == "prismatic")[0],
                    )
            mimic = joint.find("mimic")
            if mimic is not None:
                leader = prefix + mimic.get("joint", "")
                if name in self.locked:
                    r.drop("mimic joints (held by model.lock)", f"{name} (mimics {leader})")
                    joint.remove(mimic)
                else:
                    r.refused.append(
                        f"joint {name!r} mimics {leader!r}: the continuous plant cannot couple joints; "
                        f"hold it still with model.lock: {{{name}: <position>}}"
                    )
        for tr in root.iter("transmission"):
            details = []  # what Drake would warn about or ignore and a reader might take as modelled
            for el in list(tr.iter()):
                for sub in list(el):
                    text = (sub.text or "").strip()
                    if (
                        sub.tag == "mechanicalReduction"
                        and _num(text, 1.0) != 1.0
                        or sub.tag == "hardwareInterface"
                        and "Effort" not in text
                    ):
                        details.append(f"{sub.tag} {text}")
                        el.remove(sub)
            if details:
                r.drop("transmission hardware details", f"{prefix}{tr.get('name', '')}: {', '.join(details)}")

    # ------------------------------------------------------------------ SDFormat
    def sdf(self, root, folder: Path, prefix: str, path: Path) -> None:
        r = self.report
        for parent in list(root.iter()):
            for child in list(parent):
                kind = {
                    "collision": "collision geometry",
                    "light": "lights",
                    "sensor": "sensors",
                    "plugin": "other elements",
                }.get(child.tag)
                if kind is not None:
                    r.drop(kind, prefix + f"{parent.get('name', parent.tag)}: {child.get('name', child.tag)}")
                    parent.remove(child)
        for mesh in root.iter("mesh"):
            uri = mesh.find("uri")
            if uri is not None and uri.text:
                uri.text = _absolute(uri.text.strip(), folder)
        for joint in root.iter("joint"):
            name = prefix + joint.get("name", "")
            for dyn in joint.iter("dynamics"):
                for tag, what in (("friction", "Coulomb friction"), ("spring_stiffness", "a spring")):
                    el = dyn.find(tag)
                    if el is None:
                        continue
                    if _num(el.text) != 0.0:
                        r.refused.append(
                            f"joint {name!r} has {what} {_num(el.text):g} (not modelled by ffsm's continuous plant)"
                        )
                    elif tag == "friction":
                        r.drop("zero joint friction", name)
                    dyn.remove(el)
                if _num(dyn.findtext("damping")) != 0.0:
                    r.model(
                        "joint damping",
                        f"{name}: {_num(dyn.findtext('damping')):g} " + _units(joint.get("type") == "prismatic")[0],
                    )
        for inc in root.iter("include"):
            uri = inc.find("uri")
            if uri is None or not uri.text:
                continue
            ref = uri.text.strip()
            local = (
                Path(ref[len("file://") :])
                if ref.startswith("file://")
                else None
                if "://" in ref
                else Path(_absolute(ref, folder))
            )
            if local is None or not local.is_file():
                continue
            name = inc.findtext("name") or ""
            uri.text = str(self.clean(local, prefix + (name + "::" if name else ""), included=True))

    # ------------------------------------------------------------------ MJCF
    def mjcf(self, root, folder: Path, prefix: str, path: Path) -> None:
        r = self.report
        self._inline_includes(root, folder)
        compiler = root.find("compiler")
        meshdir = folder
        if compiler is not None:
            for key in ("assetdir", "meshdir"):
                if compiler.get(key):
                    meshdir = Path(_absolute(compiler.get(key), folder))
                    del compiler.attrib[key]
            compiler.attrib.pop("texturedir", None)
        for child in list(root):
            if child.tag not in MJCF_DROP:
                continue
            if child.tag in ("keyframe", "sensor"):
                entries = [prefix + (k.get("name") or k.tag) for k in child if isinstance(k.tag, str)]
            elif child.tag == "option":
                entries = [", ".join(f"{k} {v}" for k, v in child.attrib.items()) or "<option>"]
            else:
                entries = [f"<{child.tag}>"]
            for entry in entries:
                r.drop(MJCF_DROP[child.tag], entry)
            root.remove(child)
        for parent in list(root.iter()):
            for child in list(parent):
                kind = {"light": "lights", "camera": "cameras", "site": "sites"}.get(child.tag)
                if kind is not None and parent.tag != "default":  # defaults: _strip_default
                    where = parent.get("name", parent.tag)
                    r.drop(kind, prefix + (child.get("name") or f"unnamed {child.tag} in {where}"))
                    parent.remove(child)
        for attach in root.iter("attach"):
            r.refused.append(
                f"<attach model={attach.get('model')!r}>: Drake's MJCF parser does not read it (the "
                "attached model would be lost); mount the arm with model.arms instead"
            )
        # assets: meshes Drake cannot read, textures
        dropped_meshes = set()
        asset = root.find("asset")
        if asset is not None:
            for el in list(asset):
                if el.tag == "mesh":
                    f = el.get("file", "")
                    obj = stl_as_obj(Path(_absolute(f, meshdir))) if Path(f).suffix.lower() == ".stl" else None
                    if obj is not None:
                        r.model("STL meshes read as OBJ", Path(f).name)
                        el.set("file", str(obj))
                    elif f and Path(f).suffix.lower() not in MJCF_MESH_FORMATS:
                        dropped_meshes.add(el.get("name") or Path(f).stem)
                        r.drop("meshes Drake's MJCF parser cannot read", f"{Path(f).name}")
                        asset.remove(el)
                    elif f:
                        el.set("file", _absolute(f, meshdir))
                elif el.tag in ("texture", "hfield", "skin"):
                    r.drop("textures", el.get("name") or el.get("file") or el.tag)
                    asset.remove(el)
                elif el.tag == "material":
                    el.attrib.pop("texture", None)
        world = root.find("worldbody")
        defaults = _Defaults(root)
        for parent in list(root.iter()):
            for geom in list(parent.findall("geom")):
                if geom.get("mesh") in dropped_meshes:
                    if parent.tag == "body" and parent.find("inertial") is None:
                        r.refused.append(
                            f"body {prefix + parent.get('name', '')!r} takes its inertia from a mesh "
                            "Drake's MJCF parser cannot read (give it an <inertial>)"
                        )
                    parent.remove(geom)
        if world is not None:
            for geom in list(world.findall("geom")):
                r.drop("world geometry", geom.get("name") or geom.get("type", "geom"))
                world.remove(geom)
        # joints: friction, springs, damping, armature (effective values through the default classes)
        joints = {}
        for body in root.iter("body"):
            for joint in body.findall("joint"):
                name = prefix + (joint.get("name") or "")
                joints[joint.get("name") or ""] = joint
                a = defaults.attrs(joint, "joint")
                if _num(a.get("frictionloss")) != 0.0:
                    r.refused.append(
                        f"joint {name!r} has frictionloss {_num(a.get('frictionloss')):g} (the "
                        "continuous plant models no friction)"
                    )
                elif "frictionloss" in a:
                    r.drop("zero joint friction", name)
                if _num(a.get("stiffness")) != 0.0:
                    r.refused.append(
                        f"joint {name!r} has a spring (stiffness {_num(a.get('stiffness')):g}), not modelled by ffsm"
                    )
                slide = a.get("type") == "slide"
                if _num(a.get("damping")) != 0.0:
                    r.model("joint damping", f"{name}: {_num(a.get('damping')):g} {_units(slide)[0]}")
                if _num(a.get("armature")) != 0.0:
                    r.model(
                        "armature (reflected rotor inertia)", f"{name}: {_num(a.get('armature')):g} {_units(slide)[1]}"
                    )
        for el in root.iter():
            if el.tag == "joint":
                el.attrib.pop("frictionloss", None)
        # equality constraints and tendons: dropped when every joint they couple is locked
        held_tendons = set()
        for tag in ("equality", "tendon"):
            block = root.find(tag)
            if block is None:
                continue
            for el in list(block):
                names = [prefix + el.get(k) for k in ("joint1", "joint2") if el.get(k)] + [
                    prefix + j.get("joint") for j in el.findall("joint") if j.get("joint")
                ]
                label = f"{el.tag} {el.get('name') or '(unnamed)'}"
                if names and all(n in self.locked for n in names):
                    if tag == "tendon" and el.get("name"):
                        held_tendons.add(el.get("name"))
                    r.drop(
                        f"{'equality constraints' if tag == 'equality' else 'tendons'} (their joints held by "
                        "model.lock)",
                        f"{prefix}{label} ({', '.join(names)})",
                    )
                else:
                    free = [n for n in names if n not in self.locked]
                    r.refused.append(
                        f"<{tag}> {label} couples "
                        + (", ".join(free) if free else "bodies or sites")
                        + (
                            ": the continuous plant cannot couple joints; hold them still with model.lock: "
                            + "{"
                            + ", ".join(f"{n}: <position>" for n in free)
                            + "}"
                            if free
                            else ": not modelled by ffsm"
                        )
                    )
            root.remove(block)
        # actuators: servos as torque actuators on their joint, with their gear
        block = root.find("actuator")
        actuated = set()
        if block is not None:
            for act in list(block):
                label = prefix + (act.get("name") or f"unnamed {act.tag}")
                if act.get("tendon") in held_tendons:  # a gripper's tendon, its joints locked
                    r.drop("actuators of held joints", f"{label} (on tendon {act.get('tendon')})")
                    block.remove(act)
                    continue
                if act.tag in MJCF_REFUSED_ACTUATORS or not act.get("joint"):
                    target = next((k for k in ("tendon", "site", "body", "jointinparent") if act.get(k)), None)
                    r.refused.append(
                        f"actuator {label!r} ({act.tag}"
                        + (f" on {target} {act.get(target)!r}" if target else "")
                        + "): ffsm drives joints by torque actuators only"
                    )
                    continue
                actuated.add(act.get("joint"))
                if act.tag in MJCF_SERVOS:
                    a = defaults.attrs(act, act.tag, also="general")
                    gear = _nums(a.get("gear", "1"))[:1] or [1.0]
                    gains = ", ".join(
                        f"{k} {a[k]}"
                        for k in ("kp", "kv", "gainprm", "biasprm", "biastype", "gaintype", "dyntype", "ctrlrange")
                        if k in a
                    )
                    motor = ET.Element("motor", {"joint": act.get("joint"), "gear": f"{gear[0]:.17g}"})
                    if act.get("name"):
                        motor.set("name", act.get("name"))
                    for k in ("forcerange", "forcelimited"):
                        if k in a:
                            motor.set(k, a[k])
                    r.model(
                        "servo actuators as torque actuators",
                        f"{label} ({act.tag}): a torque actuator on {prefix + act.get('joint')}, gear {gear[0]:g}"
                        + (f"; its servo settings dropped ({gains})" if gains else ""),
                    )
                    block.insert(list(block).index(act), motor)
                    block.remove(act)
        unactuated = [j for j in joints if j and j not in actuated]
        if joints and not actuated:
            # no declared actuators: ffsm adds one per joint here, so that Drake keeps each joint's
            # armature (it attaches rotor inertia to declared actuators only)
            block = block if block is not None else ET.SubElement(root, "actuator")
            for j in unactuated:
                ET.SubElement(block, "motor", {"name": f"{j}_actuator", "joint": j})
            r.model(
                "actuators added by ffsm",
                f"one torque actuator per joint ({len(unactuated)}), with the joint's armature",
            )
        for el in list(root.iter()):
            for child in list(el):
                if child.tag == "default":
                    _strip_default(child)

    def _inline_includes(self, root, folder: Path) -> None:
        for parent in list(root.iter()):
            for i, inc in enumerate(list(parent)):
                if inc.tag != "include" or not inc.get("file"):
                    continue
                try:
                    sub = ET.parse(Path(_absolute(inc.get("file"), folder))).getroot()
                except (ET.ParseError, OSError):
                    continue
                idx = list(parent).index(inc)
                parent.remove(inc)
                for k, child in enumerate(list(sub) if sub.tag == "mujoco" else [sub]):
                    parent.insert(idx + k, child)


def _head(path: Path, tag: str) -> str:
    """The file's text before its root element (declaration, comments), so that the copy's
    lines are the file's."""
    import re

    text = path.read_text(encoding="utf-8", errors="replace")
    for m in re.finditer(rf"<{re.escape(tag)}[\s>/]", text):
        before = text[: m.start()]
        if before.count("<!--") == before.count("-->"):
            return re.sub(r"<\?xml[^>]*\?>", '<?xml version="1.0" encoding="utf-8"?>', before)
    return ""


def _strip_default(default) -> None:
    for el in list(default):
        if el.tag in ("site", "light", "camera"):
            default.remove(el)
        elif el.tag == "joint":
            el.attrib.pop("frictionloss", None)
        elif el.tag == "default":
            _strip_default(el)
        elif el.tag in MJCF_SERVOS + ("motor",):
            # the servo defaults are read by the pre-pass; Drake keeps a motor's gear and force range
            keep = {k: v for k, v in el.attrib.items() if k in ("gear", "forcerange", "forcelimited")}
            el.attrib.clear()
            el.attrib.update(keep)
            if el.tag != "motor":
                el.tag = "motor"


class _Defaults:
    """MJCF default classes: an element's attributes as MuJoCo resolves them (the class chain
    from 'main' down to its class, or its body's childclass, then its own)."""

    def __init__(self, root):
        self.classes, self.parent = {}, {}
        top = root.find("default")
        if top is not None:
            self._walk(top, None)
        self.childclass = {}
        self._childclass(root, None)

    def _walk(self, el, parent):
        name = el.get("class", "main")
        self.classes[name], self.parent[name] = el, parent
        for sub in el.findall("default"):
            self._walk(sub, name)

    def _childclass(self, el, inherited):
        own = el.get("childclass", inherited)
        for child in el:
            self.childclass[id(child)] = own
            self._childclass(child, own)

    def attrs(self, el, tag, also=None) -> dict:
        cls = el.get("class") or self.childclass.get(id(el)) or "main"
        chain = []
        while cls is not None and cls in self.classes:
            chain.append(cls)
            cls = self.parent[cls]
        out = {}
        for c in reversed(chain):
            for t in (also, tag) if also and also != tag else (tag,):
                d = self.classes[c].find(t)
                if d is not None:
                    out.update(d.attrib)
        out.update(el.attrib)
        return out


def clean_file(path: Path, workdir: Path, *, locked=(), prefix: str = "") -> tuple[Path, ModelReport, dict]:
    """The cleaned copy of ``path`` (written in ``workdir``, includes cleaned too), what the
    pre-pass did (module docstring; the caller raises its refusals) and the map of each copy
    to its file and whether the pre-pass changed it (to name the file in Drake's messages)."""
    report = ModelReport()
    cleaner = _Cleaner(Path(workdir), locked, report)
    out = cleaner.clean(Path(path), prefix)
    return out, report, cleaner.origin


def original_names(message: str, origin: dict) -> str:
    """Drake's message about a cleaned copy, naming the file itself (without a line number
    when the pre-pass changed that file: its lines moved)."""
    import re

    for copy, (path, changed) in origin.items():
        message = re.sub(re.escape(copy) + (r"(:\d+)?" if changed else ""), path, message)
    return message
