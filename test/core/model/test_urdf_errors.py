"""Bad URDFs and bad chain requests: each a URDFError that names what is wrong (never a crash,
never a silently wrong chain). The hardened parser refuses entity-expansion bombs and external
entities before expanding anything.
"""

from __future__ import annotations

import time

import pytest

from base_reaction_planner.core.model.urdf import URDFError, chain_from_urdf, parse_urdf
from helpers.paths import ROOT

TEST_ARM = (ROOT / "test" / "data" / "test_arm.urdf").read_text()

BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE robot [
  <!ENTITY a "aaaaaaaaaa">
  <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
  <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
  <!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">
  <!ENTITY e "&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;">
  <!ENTITY f "&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;">
  <!ENTITY g "&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;">
  <!ENTITY h "&g;&g;&g;&g;&g;&g;&g;&g;&g;&g;">
  <!ENTITY i "&h;&h;&h;&h;&h;&h;&h;&h;&h;&h;">
]>
<robot name="&i;"><link name="base_link"/></robot>
"""

EXTERNAL_ENTITY = """<?xml version="1.0"?>
<!DOCTYPE robot [ <!ENTITY secret SYSTEM "file:///etc/passwd"> ]>
<robot name="x"><link name="&secret;"/></robot>
"""


def _edit(old: str, new: str, text: str = TEST_ARM) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


def _chain_error(xml: str, root="base_link", tip="tool0", **kwargs) -> str:
    with pytest.raises(URDFError) as info:
        chain_from_urdf(xml, root, tip, **kwargs)
    return str(info.value)


def test_the_test_arm_itself_is_fine():
    assert chain_from_urdf(TEST_ARM, "base_link", "tool0").dof == 4


@pytest.mark.parametrize("xml, words", [
    ("", ["not well-formed"]),
    ("this is not XML", ["not well-formed", "line 1"]),
    ("<robot name='r'><link name='a'></robot>", ["not well-formed", "mismatched tag"]),
    ("<?xml version='1.0'?><model name='r'/>", ["not a URDF", "<model>"]),
    ('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:macro name="m"/><link name="a"/></robot>',
     ["xacro"]),
], ids=["empty", "text", "unclosed_tag", "not_robot", "xacro"])
def test_not_a_urdf(xml, words):
    with pytest.raises(URDFError) as info:
        parse_urdf(xml)
    for word in words:
        assert word in str(info.value), (word, str(info.value))


def test_an_entity_expansion_bomb_is_refused_before_expansion():
    started = time.perf_counter()
    with pytest.raises(URDFError, match=r"DTD .* not accepted"):
        parse_urdf(BILLION_LAUGHS)
    assert time.perf_counter() - started < 1.0  # refused at the DOCTYPE, nothing expanded (10⁹ bytes otherwise)


def test_an_external_entity_is_refused():
    with pytest.raises(URDFError, match="DTD"):
        parse_urdf(EXTERNAL_ENTITY)


def test_a_doctype_without_entities_is_refused_too():
    with pytest.raises(URDFError, match="DTD"):
        parse_urdf('<?xml version="1.0"?><!DOCTYPE robot><robot name="r"><link name="a"/></robot>')


@pytest.mark.parametrize("root, tip, words", [
    ("base", "tool0", ["no link 'base'", "root link", "base_link"]),
    ("base_link", "tool_0", ["no link 'tool_0'", "tip link"]),
    ("link1", "mast", ["tip link 'mast' is not below root link 'link1'"]),  # on another branch
    ("link3", "link1", ["tip link 'link1' is not below root link 'link3'"]),  # above the root
    ("camera", "tool0", ["tip link 'tool0' is not below root link 'camera'"]),  # a side branch as root
    ("base_link", "", ["no tip link given"]),
    ("tool0", "tool0", ["no revolute, continuous or prismatic joint between 'tool0' and 'tool0'"]),
    ("link4", "tool0", ["no revolute, continuous or prismatic joint"]),
])
def test_unknown_or_misplaced_root_and_tip(root, tip, words):
    message = _chain_error(TEST_ARM, root, tip)
    for word in words:
        assert word in message, (word, message)


@pytest.mark.parametrize("joint_type", ["floating", "planar"])
def test_a_floating_or_planar_joint_on_the_chain(joint_type):
    xml = _edit('<joint name="j2" type="prismatic">', f'<joint name="j2" type="{joint_type}">')
    message = _chain_error(xml)
    assert f"URDF joint 'j2' is {joint_type}" in message and "'base_link' to 'tool0'" in message


def test_a_floating_joint_off_the_chain_is_held_at_zero_like_any_other():
    xml = _edit('<joint name="pan_joint" type="revolute">', '<joint name="pan_joint" type="floating">')
    assert chain_from_urdf(xml, "base_link", "tool0").masses[2] == pytest.approx(3.3)


def test_a_mimic_joint_on_the_chain():
    xml = _edit('<limit lower="-2.5" upper="2.5" velocity="3" effort="40"/>',
                '<limit lower="-2.5" upper="2.5" velocity="3" effort="40"/><mimic joint="j1" multiplier="2"/>')
    assert "URDF joint 'j4' mimics 'j1'" in _chain_error(xml)


def test_an_unknown_joint_type():
    xml = _edit('<joint name="j2" type="prismatic">', '<joint name="j2" type="spherical">')
    assert "URDF joint 'j2': unknown type 'spherical'" in _chain_error(xml)


def test_a_link_with_two_parents():
    xml = _edit("</robot>", '<joint name="extra" type="fixed"><parent link="mast"/><child link="link3"/></joint></robot>')
    message = _chain_error(xml)
    assert "link 'link3' has two parents (joints 'j3' and 'extra')" in message and "closed loops" in message


def test_a_closed_loop_without_two_parents():
    """world → base_link ... and a joint making world the child of link1: a cycle, no second parent."""
    xml = _edit("</robot>", '<joint name="back" type="fixed"><parent link="link1"/><child link="world"/></joint></robot>')
    assert "closed loop through links" in _chain_error(xml)


def test_two_root_links():
    xml = _edit("</robot>", '<link name="lonely"/></robot>')
    message = _chain_error(xml)
    assert "one root link" in message and "lonely" in message and "world" in message


@pytest.mark.parametrize("old, new, words", [
    ('<mass value="4"/>', '<mass value="-4"/>', ["URDF link 'link1'", "negative mass -4"]),
    ('ixx="0.05" ixy="0.002" ixz="-0.001" iyy="0.04"', 'ixx="0.05" ixy="0.002" ixz="-0.001" iyy="-0.04"',
     ["URDF link 'link1'", "not positive semi-definite"]),
    ('<mass value="4"/>', '<mass value="four"/>', ["URDF link 'link1'", "value='four'", "not 1 number"]),
    ('<mass value="4"/>', '<mass value="nan"/>', ["URDF link 'link1'", "finite"]),
    ('<mass value="4"/>', '', ["URDF link 'link1'", "needs <mass> and <inertia>"]),
    (' izz="0.03"/>', '/>', ["URDF link 'link1'", "needs the attribute 'izz'"]),
    ('<origin xyz="0.3 0.05 0.2" rpy="-0.4 0.1 0.2"/>', '<origin xyz="0.3 0.05" rpy="-0.4 0.1 0.2"/>',
     ["URDF joint 'j2'", "must be 3 finite numbers"]),
    ('<axis xyz="0.48 0.6 0.64"/>', '<axis xyz="0 0 0"/>', ["URDF joint 'j2'", "axis is zero"]),
    ('<limit lower="-3" upper="3" velocity="2.5" effort="120"/>', '', ["URDF joint 'j1'", "needs a <limit>"]),
    ('<limit lower="-0.5" upper="0.5" velocity="0.5" effort="300"/>', '', ["URDF joint 'j2'", "prismatic joint needs"]),
    ('<limit lower="-3" upper="3" velocity="2.5" effort="120"/>', '<limit lower="-3" upper="3" effort="120"/>',
     ["URDF joint 'j1'", "'velocity'"]),
    ('<limit lower="-3" upper="3" velocity="2.5" effort="120"/>', '<limit lower="3" upper="-3" velocity="2.5" effort="120"/>',
     ["URDF joint 'j1'", "lower 3 exceeds upper -3"]),
    ('<limit lower="-3" upper="3" velocity="2.5" effort="120"/>', '<limit lower="-3" upper="3" velocity="-1" effort="120"/>',
     ["URDF joint 'j1'", "must be >= 0"]),
    ('<child link="link2"/>', '<child link="link_2"/>', ["URDF joint 'j2'", "child 'link_2' is not a <link>"]),
    ('<parent link="link2"/>', '', ["URDF joint 'j3'", "needs <parent link=...>"]),
    ('<link name="link2"/>', '<link name="link2"/><link name="link2"/>', ["two links named 'link2'"]),
    ('<joint name="j3" type="continuous">', '<joint name="j2" type="continuous">', ["two joints named 'j2'"]),
    ('<link name="link2"/>', '<link/>', ["<link> without a name"]),
    ('<inertial>\n      <origin xyz="0.02 -0.03 0.1"', '<inertial><origin/></inertial><inertial>\n      <origin xyz="0.02 -0.03 0.1"',
     ["URDF link 'link1'", "more than one <inertial>"]),
], ids=["negative_mass", "indefinite_inertia", "mass_not_a_number", "mass_nan",
        "inertial_without_mass", "inertia_attribute_missing", "origin_two_numbers", "zero_axis",
        "revolute_without_limit", "prismatic_without_limit", "limit_without_velocity", "lower_above_upper",
        "negative_velocity", "child_not_a_link", "no_parent", "duplicate_link", "duplicate_joint",
        "nameless_link", "two_inertials"])
def test_malformed_elements_are_named(old, new, words):
    message = _chain_error(_edit(old, new))
    for word in words:
        assert word in message, (word, message)


def test_a_base_frame_not_rigidly_attached_to_the_root():
    message = _chain_error(TEST_ARM, base_frame="mast")
    assert "base frame 'mast' is not rigidly attached to root link 'base_link'" in message
    assert "'mast_joint'" in message and "revolute" in message
    assert "is not a link" in _chain_error(TEST_ARM, base_frame="station")


def test_a_massless_body_with_an_indefinite_inertia_is_refused():
    xml = _edit('<mass value="4"/>', '<mass value="0"/>')
    xml = _edit('ixx="0.05" ixy="0.002" ixz="-0.001" iyy="0.04"', 'ixx="0.05" ixy="0.002" ixz="-0.001" iyy="-0.04"', xml)
    message = _chain_error(xml)
    assert "URDF link 'link1'" in message and "positive semi-definite" in message


def test_an_unphysical_inertia_is_an_error_of_the_chains_that_take_its_link():
    """The mast's indefinite tensor (helpers.urdf_cases.POINT_MASSES) hangs off the base of the arm's chain, so
    that chain loads; a chain through the mast takes it and is refused, naming the link and its moments."""
    from helpers.urdf_cases import POINT_MASSES

    assert chain_from_urdf(POINT_MASSES, "base_link", "tool0").dof == 4
    message = _chain_error(POINT_MASSES, "base_link", "mast")
    assert "URDF link 'mast'" in message and "not positive semi-definite" in message and "-3.5e-08" in message
