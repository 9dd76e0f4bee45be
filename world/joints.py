"""Joint, body, site and sensor addresses of a compiled model, looked up by name."""

from __future__ import annotations

import mujoco

from world.errors import UnknownNameError

__all__ = ("ModelIndex",)


class ModelIndex:
    """Name lookups for one :class:`mujoco.MjModel`, with errors that list the names.

    Args:
        model: the compiled model.
    """

    def __init__(self, model: mujoco.MjModel) -> None:
        self._model = model

    def _id(self, objtype: mujoco.mjtObj, kind: str, name: str) -> int:
        i = int(mujoco.mj_name2id(self._model, objtype, name))
        if i < 0:
            count = {
                mujoco.mjtObj.mjOBJ_JOINT: self._model.njnt,
                mujoco.mjtObj.mjOBJ_BODY: self._model.nbody,
                mujoco.mjtObj.mjOBJ_SITE: self._model.nsite,
                mujoco.mjtObj.mjOBJ_SENSOR: self._model.nsensor,
                mujoco.mjtObj.mjOBJ_ACTUATOR: self._model.nu,
                mujoco.mjtObj.mjOBJ_CAMERA: self._model.ncam,
                mujoco.mjtObj.mjOBJ_GEOM: self._model.ngeom,
            }[objtype]
            names = (mujoco.mj_id2name(self._model, objtype, j) for j in range(count))
            raise UnknownNameError(kind, name, (n for n in names if n))
        return i

    def joint_id(self, name: str) -> int:
        """Joint id of ``name``."""
        return self._id(mujoco.mjtObj.mjOBJ_JOINT, "joint", name)

    def qpos_adr(self, joint: str) -> int:
        """Address of a joint's first position in ``qpos``."""
        return int(self._model.jnt_qposadr[self.joint_id(joint)])

    def qvel_adr(self, joint: str) -> int:
        """Address of a joint's first velocity in ``qvel``."""
        return int(self._model.jnt_dofadr[self.joint_id(joint)])

    def joint_range(self, joint: str) -> tuple[float, float]:
        """Position limits of a limited joint [m or rad]; (-inf, inf) if unlimited."""
        j = self.joint_id(joint)
        if not self._model.jnt_limited[j]:
            return (float("-inf"), float("inf"))
        low, high = self._model.jnt_range[j]
        return (float(low), float(high))

    def body_id(self, name: str) -> int:
        """Body id of ``name``."""
        return self._id(mujoco.mjtObj.mjOBJ_BODY, "body", name)

    def site_id(self, name: str) -> int:
        """Site id of ``name``."""
        return self._id(mujoco.mjtObj.mjOBJ_SITE, "site", name)

    def camera_id(self, name: str) -> int:
        """Camera id of ``name``."""
        return self._id(mujoco.mjtObj.mjOBJ_CAMERA, "camera", name)

    def geom_id(self, name: str) -> int:
        """Geom id of ``name``."""
        return self._id(mujoco.mjtObj.mjOBJ_GEOM, "geom", name)

    def actuator_id(self, name: str) -> int:
        """Actuator id of ``name``."""
        return self._id(mujoco.mjtObj.mjOBJ_ACTUATOR, "actuator", name)

    def sensor_slice(self, name: str) -> slice:
        """Where a sensor's values sit in ``sensordata``."""
        i = self._id(mujoco.mjtObj.mjOBJ_SENSOR, "sensor", name)
        adr = int(self._model.sensor_adr[i])
        return slice(adr, adr + int(self._model.sensor_dim[i]))

    def subtree_body_ids(self, root: str) -> tuple[int, ...]:
        """Ids of ``root`` and every body below it."""
        r = self.body_id(root)
        out = []
        for b in range(self._model.nbody):
            a = b
            while a > 0 and a != r:
                a = int(self._model.body_parentid[a])
            if a == r:
                out.append(b)
        return tuple(out)
