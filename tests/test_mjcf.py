"""Every MJCF file compiles on its own, and the hand is what the paper describes."""

import glob
import os

import mujoco
import numpy as np
import pytest

from dmgait import assets
from dmgait import hand as hand_module

FILES = sorted(glob.glob(os.path.join(str(assets.XML_DIR), '**', '*.xml'), recursive=True))


@pytest.mark.parametrize('path', [f for f in FILES if not f.endswith('common.xml')],
                         ids=os.path.basename)
def test_compiles_alone(path):
  mujoco.MjModel.from_xml_path(path)


def test_hand_is_five_fingers_of_three_hinges_with_torque_limited_servos():
  model = mujoco.MjModel.from_xml_path(assets.path('hand.xml'))
  assert model.njnt == 15 and model.nu == 15
  assert set(model.jnt_type.tolist()) == {int(mujoco.mjtJoint.mjJNT_HINGE)}
  np.testing.assert_allclose(model.actuator_forcerange, np.tile([-0.5, 0.5], (15, 1)))
  bases = [model.body(f'finger{i}').pos for i in range(5)]
  azimuths = np.degrees(np.arctan2([b[1] for b in bases], [b[0] for b in bases])) % 360
  np.testing.assert_allclose(azimuths, [0, 72, 144, 216, 288], atol=0.01)
  tips = [model.geom(f'finger{i}_tip') for i in range(5)]
  assert all(int(t.type[0]) == int(mujoco.mjtGeom.mjGEOM_SPHERE) for t in tips)


def test_hand_entity_exposes_its_parts():
  hand = hand_module.Hand()
  assert len(hand.joints) == len(hand.actuators) == 15
  assert [a.joint for a in hand.actuators] == list(hand.joints)
  assert len(hand.fingertips) == 5 and hand.palm_frame.name == 'palm_frame'
