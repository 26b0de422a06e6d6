"""A serial chain from a URDF (the XML text of ``robot_description``), between a root and a tip link.

What becomes what (see also :mod:`.chain`):

* The **chain joints** are the revolute, continuous and prismatic joints on
  the path from ``root`` down to ``tip``; joint i's placement is its
  ``<origin>`` composed with the fixed joints before it on the path, its
  axis its ``<axis>`` (URDF's default (1, 0, 0); normalised). A continuous
  joint is a revolute joint without position limits. A floating, planar or
  mimic joint on the path is an error.
* **Body i** is the child link of chain joint i together with everything that
  hangs from it below the root and is not past the next chain joint: links on
  fixed joints (the fixed joints of the path included), side branches (a
  camera on the forearm) and links past the tip (a gripper's fingers). Joints
  off the chain are held at zero, so all of that moves rigidly with body i
  and is lumped into it exactly (:meth:`.Inertial.expressed_in`, ``+``).
* Links above the root, on other branches from it, or fixed to it before the
  first chain joint belong to the **base**: their mass is not part of the arm.
* The **base frame** is the root link, or another link of the base rigidly
  attached to it (``base_frame``); the **tool point** is ``tool_xyz`` [m] in
  the tip link's frame.
* **Limits** from ``<limit>``: lower/upper (not for continuous joints),
  velocity and effort; 0 for velocity or effort means none (as MoveIt reads
  it). Acceleration limits are not in URDF (:mod:`.joint_limits` adds them).

Refused with a :class:`URDFError` naming the element: text that is not XML or
has a DTD (:mod:`.safe_xml`), a root element that is not ``<robot>``,
unprocessed xacro, duplicate or missing names, a joint whose parent or child
is not a link, a link with two parents or a closed loop, more than one root
link, an unknown joint type, a revolute or prismatic joint without
``<limit>`` (URDF requires one), a negative mass, malformed numbers; and, for
the chain, an unknown root or tip, a tip not below the root, a floating,
planar or mimic joint on the path, a base frame not rigidly attached to the
root, and a body that takes a link whose inertia is not positive
semi-definite. A point mass (a zero or degenerate tensor with mass) is a
physical body and is accepted, as Pinocchio and KDL accept it; an
unphysical tensor on a link no chain body takes (a sensor on a mobile base)
is not an error of that chain.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from base_reaction_planner.core.model.chain import (
    PRISMATIC,
    REVOLUTE,
    Inertial,
    JointLimits,
    Link,
    SerialChain,
)
from base_reaction_planner.core.model.safe_xml import Element, XMLError, parse_xml
from base_reaction_planner.core.model.transforms import inverse, translation, xyz_rpy_transform

MOVABLE_TYPES = {"revolute": REVOLUTE, "continuous": REVOLUTE, "prismatic": PRISMATIC}
JOINT_TYPES = (*MOVABLE_TYPES, "fixed", "floating", "planar")
LIMITED_TYPES = ("revolute", "prismatic")  # URDF requires <limit> on these
PSD_TOLERANCE = 1e-12  # a principal moment below −this × the largest is negative, not rounding


class URDFError(ValueError):
    """A URDF that cannot be read, or a chain that cannot be taken from it."""


class UnphysicalInertia(URDFError):
    """A link's inertia that no rigid body has: an error of a chain only if one of its bodies takes that link."""


@dataclass(frozen=True)
class URDFLimit:
    """A joint's ``<limit>``: lower, upper [rad | m], velocity [rad/s | m/s], effort [N m | N]."""

    lower: float
    upper: float
    velocity: float
    effort: float


@dataclass(frozen=True)
class URDFJoint:
    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray  # (4, 4) child link frame in the parent link frame at q = 0
    axis: np.ndarray  # (3,) unit, in the joint (= child link) frame
    limit: URDFLimit | None
    mimic: str | None  # the mimicked joint, if any
    line: int


@dataclass(frozen=True)
class URDFLink:
    name: str
    inertial: Inertial  # in the link frame; massless without <inertial>
    line: int
    error: str = ""  # why its <inertial> is unusable; refused when a chain body takes this link


@dataclass(frozen=True)
class URDFModel:
    """The kinematic tree of a URDF: links, joints, and who is whose parent."""

    name: str
    links: dict[str, URDFLink]
    joints: dict[str, URDFJoint]
    parent_joint: dict[str, URDFJoint]  # child link name → the joint above it
    child_joints: dict[str, tuple[URDFJoint, ...]]  # link name → joints below it, document order
    root: str

    def path(self, root: str, tip: str) -> list[URDFJoint]:
        """The joints from ``root`` down to ``tip``, in that order."""
        for label, name in (("root", root), ("tip", tip)):
            if name not in self.links:
                raise URDFError(f"URDF {self.name!r}: no link {name!r} (the {label} link); links: "
                                f"{_listing(self.links)}")
        joints = []
        link = tip
        while link != root:
            joint = self.parent_joint.get(link)
            if joint is None:
                raise URDFError(f"URDF {self.name!r}: tip link {tip!r} is not below root link {root!r} "
                                f"(going up from {tip!r} reaches {link!r}, the tree's root, without meeting it)")
            joints.append(joint)
            link = joint.parent
        return joints[::-1]


def _listing(names, limit: int = 12) -> str:
    names = list(names)
    shown = ", ".join(names[:limit])
    return shown + (f", … ({len(names)} in all)" if len(names) > limit else "")


def _floats(element: Element, attribute: str, count: int, default, where: str) -> np.ndarray:
    text = element.attrib.get(attribute)
    if text is None:
        if default is None:
            raise URDFError(f"{where}: <{element.tag}> (line {element.line}) needs the attribute {attribute!r}")
        return np.array(default, dtype=float)
    try:
        values = np.array([float(v) for v in text.split()], dtype=float)
    except ValueError:
        raise URDFError(f"{where}: <{element.tag} {attribute}={text!r}> (line {element.line}) is not "
                        f"{count} number{'s' if count > 1 else ''}") from None
    if values.size != count or not np.all(np.isfinite(values)):
        raise URDFError(f"{where}: <{element.tag} {attribute}={text!r}> (line {element.line}) must be "
                        f"{count} finite number{'s' if count > 1 else ''}")
    return values


def _one(element: Element, tag: str, where: str) -> Element | None:
    found = element.find_all(tag)
    if len(found) > 1:
        raise URDFError(f"{where}: more than one <{tag}> (lines {', '.join(str(e.line) for e in found)})")
    return found[0] if found else None


def _origin(element: Element, where: str) -> np.ndarray:
    origin = _one(element, "origin", where)
    if origin is None:
        return np.eye(4)
    return xyz_rpy_transform(_floats(origin, "xyz", 3, (0.0, 0.0, 0.0), where),
                             _floats(origin, "rpy", 3, (0.0, 0.0, 0.0), where))


def _name(element: Element, what: str) -> str:
    name = element.attrib.get("name", "").strip()
    if not name:
        raise URDFError(f"URDF: a <{what}> without a name (line {element.line})")
    return name


def _inertial(element: Element, where: str) -> Inertial:
    inertial = _one(element, "inertial", where)
    if inertial is None:
        return Inertial(owner=where)
    frame = _origin(inertial, where)
    mass_element = _one(inertial, "mass", where)
    tensor_element = _one(inertial, "inertia", where)
    if mass_element is None or tensor_element is None:
        raise URDFError(f"{where}: <inertial> (line {inertial.line}) needs <mass> and <inertia>")
    mass = float(_floats(mass_element, "value", 1, None, where)[0])
    if mass < 0.0:
        raise URDFError(f"{where}: negative mass {mass:g} kg (line {mass_element.line})")
    ixx, ixy, ixz, iyy, iyz, izz = (float(_floats(tensor_element, k, 1, None, where)[0])
                                    for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"))
    tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    eigenvalues = np.linalg.eigvalsh(tensor)
    if mass > 0.0 and eigenvalues[0] < -PSD_TOLERANCE * max(float(np.max(np.abs(eigenvalues))), 1e-300):
        raise UnphysicalInertia(f"{where}: the inertia (line {tensor_element.line}) of a body of {mass:g} kg is "
                                f"not positive semi-definite: principal moments "
                                f"{', '.join(f'{v:.6g}' for v in eigenvalues)} kg m^2")
    rot = frame[:3, :3]
    try:
        return Inertial(mass, frame[:3, 3], rot @ tensor @ rot.T, owner=where)
    except ValueError as exc:  # e.g. a massless body with an indefinite tensor
        raise UnphysicalInertia(str(exc)) from None


def _limit(element: Element, joint_type: str, where: str) -> URDFLimit | None:
    limit = _one(element, "limit", where)
    if limit is None:
        if joint_type in LIMITED_TYPES:
            raise URDFError(f"{where}: a {joint_type} joint needs a <limit> (URDF requires lower, upper, "
                            f"velocity and effort for it)")
        return None
    lower = float(_floats(limit, "lower", 1, (0.0,), where)[0])
    upper = float(_floats(limit, "upper", 1, (0.0,), where)[0])
    velocity = float(_floats(limit, "velocity", 1, None, where)[0])
    effort = float(_floats(limit, "effort", 1, None, where)[0])
    if velocity < 0.0 or effort < 0.0:
        raise URDFError(f"{where}: <limit> (line {limit.line}) velocity and effort must be >= 0 "
                        f"(0: none), got velocity {velocity:g}, effort {effort:g}")
    if joint_type in LIMITED_TYPES and lower > upper:
        raise URDFError(f"{where}: <limit> (line {limit.line}) lower {lower:g} exceeds upper {upper:g}")
    return URDFLimit(lower, upper, velocity, effort)


def _joint(element: Element) -> URDFJoint:
    name = _name(element, "joint")
    where = f"URDF joint {name!r}"
    joint_type = element.attrib.get("type", "")
    if joint_type not in JOINT_TYPES:
        raise URDFError(f"{where}: unknown type {joint_type!r} (line {element.line}); URDF joint types: "
                        f"{', '.join(JOINT_TYPES)}")
    ends = {}
    for end in ("parent", "child"):
        tag = _one(element, end, where)
        link = tag.attrib.get("link", "").strip() if tag is not None else ""
        if not link:
            raise URDFError(f"{where}: needs <{end} link=...> (line {element.line})")
        ends[end] = link
    axis_element = _one(element, "axis", where)
    axis = np.array([1.0, 0.0, 0.0]) if axis_element is None else _floats(axis_element, "xyz", 3, None, where)
    norm = float(np.linalg.norm(axis))
    if joint_type in MOVABLE_TYPES and norm < 1e-9:
        raise URDFError(f"{where}: the axis is zero (line {axis_element.line})")
    mimic = _one(element, "mimic", where)
    return URDFJoint(name, joint_type, ends["parent"], ends["child"], _origin(element, where),
                     axis / norm if norm >= 1e-9 else axis, _limit(element, joint_type, where),
                     mimic.attrib.get("joint", "?") if mimic is not None else None, element.line)


def _check_tree(name: str, links: dict, joints: dict) -> tuple[dict, dict, str]:
    parent_joint: dict[str, URDFJoint] = {}
    child_joints: dict[str, list[URDFJoint]] = {link: [] for link in links}
    for joint in joints.values():
        for end in ("parent", "child"):
            if getattr(joint, end) not in links:
                raise URDFError(f"URDF joint {joint.name!r}: its {end} {getattr(joint, end)!r} is not a <link>")
        other = parent_joint.get(joint.child)
        if other is not None:
            raise URDFError(f"URDF {name!r}: link {joint.child!r} has two parents (joints {other.name!r} and "
                            f"{joint.name!r}): a URDF is a tree, closed loops are not supported")
        parent_joint[joint.child] = joint
        child_joints[joint.parent].append(joint)
    for start in links:  # every link must reach a root going up: otherwise it sits on a loop
        seen = [start]
        link = start
        while link in parent_joint:
            link = parent_joint[link].parent
            if link in seen:
                loop = seen[seen.index(link):] + [link]
                raise URDFError(f"URDF {name!r}: closed loop through links {' -> '.join(loop[::-1])}")
            seen.append(link)
    roots = [link for link in links if link not in parent_joint]
    if len(roots) != 1:
        raise URDFError(f"URDF {name!r}: a URDF has one root link, this one has {len(roots)}: {_listing(roots)}")
    return parent_joint, {k: tuple(v) for k, v in child_joints.items()}, roots[0]


@functools.lru_cache(maxsize=8)
def parse_urdf(xml: str) -> URDFModel:
    """The tree of a URDF document (cached: the node rebuilds its chain for every request)."""
    try:
        root = parse_xml(xml, "URDF")
    except XMLError as exc:
        raise URDFError(str(exc)) from None
    if root.tag != "robot":
        raise URDFError(f"not a URDF: the root element is <{root.tag}>, not <robot>")
    if any(":" in element.tag and element.tag.split(":")[0] == "xacro" for element in _walk(root)):
        raise URDFError("URDF: contains xacro elements: run xacro first and pass its output")
    name = root.attrib.get("name", "")
    links: dict[str, URDFLink] = {}
    joints: dict[str, URDFJoint] = {}
    for element in root.find_all("link"):
        link_name = _name(element, "link")
        if link_name in links:
            raise URDFError(f"URDF {name!r}: two links named {link_name!r} (lines {links[link_name].line}, "
                            f"{element.line})")
        try:
            links[link_name] = URDFLink(link_name, _inertial(element, f"URDF link {link_name!r}"), element.line)
        except UnphysicalInertia as exc:  # refused when a chain body takes this link (chain_from_urdf)
            links[link_name] = URDFLink(link_name, Inertial(owner=f"URDF link {link_name!r}"), element.line, str(exc))
    for element in root.find_all("joint"):
        joint = _joint(element)
        if joint.name in joints:
            raise URDFError(f"URDF {name!r}: two joints named {joint.name!r} (lines {joints[joint.name].line}, "
                            f"{joint.line})")
        joints[joint.name] = joint
    if not links:
        raise URDFError(f"URDF {name!r} has no <link>")
    parent_joint, child_joints, tree_root = _check_tree(name, links, joints)
    return URDFModel(name, links, joints, parent_joint, child_joints, tree_root)


def _walk(element: Element):
    yield element
    for child in element.children:
        yield from _walk(child)


def _joint_limits(joint: URDFJoint) -> JointLimits:
    limit = joint.limit
    owner = f"URDF joint {joint.name!r}"
    if limit is None:  # continuous without <limit>
        return JointLimits(owner=owner)
    bounded = joint.type != "continuous"
    return JointLimits(
        lower=limit.lower if bounded else -np.inf,
        upper=limit.upper if bounded else np.inf,
        velocity=limit.velocity if limit.velocity > 0.0 else np.inf,
        effort=limit.effort if limit.effort > 0.0 else np.inf,
        owner=owner,
    )


def _base_transform(model: URDFModel, root: str, base_frame: str) -> np.ndarray:
    """The root link's frame in ``base_frame``, a link joined to the root by fixed joints only."""
    if base_frame not in model.links:
        raise URDFError(f"URDF {model.name!r}: base frame {base_frame!r} is not a link of the URDF")

    def up(link):  # (link, pose of link in it) going up to the tree's root
        pose, out = np.eye(4), [(link, np.eye(4))]
        while link in model.parent_joint:
            joint = model.parent_joint[link]
            if joint.type != "fixed":
                return out, joint
            pose = joint.origin @ pose
            link = joint.parent
            out.append((link, pose))
        return out, None

    from_root, root_stop = up(root)
    from_base, base_stop = up(base_frame)
    base_poses = dict(from_base)
    for link, root_in_link in from_root:  # the lowest common ancestor reached by fixed joints from both
        if link in base_poses:
            return inverse(base_poses[link]) @ root_in_link
    stop = root_stop or base_stop
    why = f" (joint {stop.name!r} between them is {stop.type})" if stop is not None else ""
    raise URDFError(f"URDF {model.name!r}: base frame {base_frame!r} is not rigidly attached to root link "
                    f"{root!r}{why}: the wrench and goal must be in a frame of the base")


def chain_from_urdf(xml: str, root: str = "", tip: str = "", tool_xyz=(0.0, 0.0, 0.0),
                    gravity=(0.0, 0.0, 0.0), base_frame: str = "") -> SerialChain:
    """The :class:`SerialChain` from link ``root`` (default: the URDF's root link) to link ``tip``.

    ``tool_xyz`` [m] is the end-effector point in the tip link's frame,
    ``gravity`` [m/s²] is in the base frame, ``base_frame`` (default: the
    root link) a link rigidly attached to the root in which the wrench, the
    goal and gravity are expressed. Raises :class:`URDFError`.
    """
    model = parse_urdf(xml)
    root = root or model.root
    if not tip:
        raise URDFError(f"URDF {model.name!r}: no tip link given (the chain ends at the tip link; links: "
                        f"{_listing(model.links)})")
    path = model.path(root, tip)
    movable = [joint for joint in path if joint.type != "fixed"]
    for joint in path:
        if joint.type not in MOVABLE_TYPES and joint.type != "fixed":
            raise URDFError(f"URDF joint {joint.name!r} is {joint.type}: only revolute, continuous, prismatic "
                            f"and fixed joints can lie on the chain from {root!r} to {tip!r}")
        if joint.mimic is not None:
            raise URDFError(f"URDF joint {joint.name!r} mimics {joint.mimic!r}: a mimic joint cannot lie on the "
                            f"chain from {root!r} to {tip!r} (each chain joint is planned on its own)")
    if not movable:
        raise URDFError(f"URDF {model.name!r}: no revolute, continuous or prismatic joint between {root!r} and "
                        f"{tip!r}")

    # Placements: fixed joints on the path are composed into the next chain joint's placement.
    placements, pending = [], np.eye(4)
    for joint in path:
        pending = pending @ joint.origin
        if joint.type != "fixed":
            placements.append(pending)
            pending = np.eye(4)
    tool_transform = pending @ translation(tool_xyz)

    # Bodies: every link below the first chain joint belongs to the last chain joint above it.
    index = {joint.name: i for i, joint in enumerate(movable)}
    bodies = [Inertial(owner=f"URDF link {joint.child!r}") for joint in movable]
    stack = [(movable[0].child, 0, np.eye(4))]
    while stack:
        link, owner, pose = stack.pop()
        if model.links[link].error:
            raise URDFError(model.links[link].error)
        bodies[owner] = bodies[owner] + model.links[link].inertial.expressed_in(pose)
        for joint in model.child_joints[link]:
            if joint.name in index:
                stack.append((joint.child, index[joint.name], np.eye(4)))
            else:  # off the chain, or fixed on it: held at zero, moves with this body
                stack.append((joint.child, owner, pose @ joint.origin))

    try:
        links = tuple(
            Link(joint.name, MOVABLE_TYPES[joint.type], placement, joint.axis, body, _joint_limits(joint),
                 body_name=joint.child)
            for joint, placement, body in zip(movable, placements, bodies)
        )
        base = np.eye(4) if base_frame in ("", root) else _base_transform(model, root, base_frame)
        return SerialChain(links, base, tool_transform, np.asarray(gravity, dtype=float), base_frame or root)
    except URDFError:
        raise
    except ValueError as exc:
        raise URDFError(str(exc)) from None

