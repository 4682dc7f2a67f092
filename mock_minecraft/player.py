"""The agent's body: a 0.6 x 1.8 player driven the way Malmo's command handlers drive it.

``tick`` runs one client tick of ``EntityPlayerSP.onLivingUpdate`` (PHYSICS.md section 0): Malmo's
movement input (forward velocity ramped over 6 ticks, strafe, jump and crouch flags, turning at
``turnSpeedDegs``), then jump, input decay x0.98, acceleration, the collision move, gravity, drag
and friction. It also keeps the stats FullStats reports (distance walked and fallen, time alive).
"""

from __future__ import annotations

import hashlib
import math
import uuid
from math import floor, sqrt

from mock_minecraft.inventory import Inventory
from mock_minecraft.jsonfmt import to_float32
from mock_minecraft.physics import GRAVITY, VERTICAL_DRAG, FeetPosition, move
from mock_minecraft.world import VoxelWorld

HALF_WIDTH = 0.3
HEIGHT = 1.8
STEP_HEIGHT = 0.6
EYE_HEIGHT = 1.62
JUMP_MOTION = 0.42
WALK_SPEED = to_float32(0.1)            # the player's movement-speed attribute
AIR_ACCELERATION = 0.02                 # jumpMovementFactor
AIR_FRICTION = 0.91
INERTIA_TICKS = 6                       # Malmo's mInertiaTicks for ``move``
CROUCH_FACTOR = 0.3
STANDING_MOTION_Y = (0.0 - GRAVITY) * VERTICAL_DRAG


def offline_uuid(name: str) -> str:
    """The UUID an offline-mode client gives a player name (Java ``nameUUIDFromBytes``)."""
    digest = bytearray(hashlib.md5(f"OfflinePlayer:{name}".encode()).digest())
    digest[6] = (digest[6] & 0x0F) | 0x30
    digest[8] = (digest[8] & 0x3F) | 0x80
    return str(uuid.UUID(bytes=bytes(digest)))


class Player(FeetPosition):
    """Position, motion, inputs and stats of the one agent of a mission."""

    def __init__(self, name: str, x: float, y: float, z: float, yaw: float, pitch: float,
                 turn_speed_degs: float = 180.0, creative: bool = False):
        self.name = name
        self.uuid = offline_uuid(name)
        self.box = [0.0] * 6
        #: (box corners, (x, y, z) as Java prints them): observations.position_json's memo
        self.position_json: tuple | None = None
        self.set_position(x, y, z)
        self.yaw = to_float32(yaw)
        self.pitch = to_float32(pitch)
        self.motion = [0.0, 0.0, 0.0]
        self.on_ground = False
        self.jump_ticks = 0
        self.fall_distance = 0.0
        self.creative = creative
        self.turn_speed_degs = turn_speed_degs
        # Malmo's CommandForWheeledRobotNavigation state:
        self.target_velocity = 0.0
        self.velocity = 0.0
        self.ticks_since_velocity_change = 0
        self.move_strafe = 0.0
        self.jump_held = False
        self.sneaking = False
        self.yaw_scale = 0.0
        self.pitch_scale = 0.0
        #: this tick's wall time over MsPerTick: continuous turns integrate wall time (free clock)
        self.turn_factor = 1.0
        # Stats (FullStats):
        self.walked_cm = 0
        self.fallen_cm = 0
        self.time_alive = 0
        self.inventory = Inventory()

    # -- position ---------------------------------------------------------------------------------
    @property
    def server_pitch(self) -> float:
        """The pitch Minecraft's server holds (FullStats ``Pitch``): it clamps what the client
        sends to [-90, 90], while a discrete ``look`` leaves the client's own pitch unclamped."""
        pitch = self.pitch
        return -90.0 if pitch < -90.0 else (90.0 if pitch > 90.0 else pitch)

    def set_position(self, x: float, y: float, z: float) -> None:
        self.box[:] = [x - HALF_WIDTH, y, z - HALF_WIDTH, x + HALF_WIDTH, y + HEIGHT, z + HALF_WIDTH]

    def settle(self, world: VoxelWorld) -> None:
        """Start as a player who has been standing a while: on the ground if there is ground."""
        below = [self.box[0], self.box[1] - 1e-3, self.box[2], self.box[3], self.box[1], self.box[5]]
        if world.collision_boxes(*below):
            self.on_ground = True
            self.motion[1] = STANDING_MOTION_Y

    # -- Malmo's movement input --------------------------------------------------------------------
    def set_target_velocity(self, value: float) -> None:
        if value != self.target_velocity:
            self.target_velocity = value
            self.ticks_since_velocity_change = 0

    def _update_input(self) -> float:
        """``updateState``: ramp forward velocity, apply crouch, turn. Returns moveForward."""
        self.ticks_since_velocity_change += 1
        k = self.ticks_since_velocity_change
        if k <= INERTIA_TICKS:
            self.velocity = to_float32(self.velocity + (self.target_velocity - self.velocity) * (k / INERTIA_TICKS))
        else:
            self.velocity = self.target_velocity
        forward = self.velocity
        if self.sneaking:
            self.move_strafe = to_float32(self.move_strafe * CROUCH_FACTOR)   # Malmo compounds strafe
            forward = to_float32(forward * CROUCH_FACTOR)
        if self.yaw_scale:
            self.yaw = to_float32(self.yaw + self.yaw_scale * self.turn_speed_degs / 20.0 * self.turn_factor)
        if self.pitch_scale:
            self.pitch = to_float32(min(90.0, max(-90.0, self.pitch + self.pitch_scale * self.turn_speed_degs / 20.0 * self.turn_factor)))
        return forward

    # -- one tick -------------------------------------------------------------------------------------
    def tick(self, world: VoxelWorld) -> None:
        forward = self._update_input()
        motion = self.motion
        if self.jump_ticks > 0:
            self.jump_ticks -= 1
        for axis in range(3):
            if -0.003 < motion[axis] < 0.003:
                motion[axis] = 0.0
        if self.jump_held:
            if self.on_ground and self.jump_ticks == 0:
                motion[1] = JUMP_MOTION
                self.jump_ticks = 10
        else:
            self.jump_ticks = 0
        strafe = self.move_strafe * 0.98
        forward *= 0.98
        if self.on_ground:
            below = world.states[world.get(floor(self.x), floor(self.box[1] - 1.0), floor(self.z))]
            friction = to_float32(below.slipperiness * 0.91)
            acceleration = WALK_SPEED * (0.16277136 / (friction * friction * friction))
        else:
            friction = AIR_FRICTION
            acceleration = AIR_ACCELERATION
        self._accelerate(strafe, forward, acceleration)
        x0, z0 = self.x, self.z
        result = move(world, self.box, motion[0], motion[1], motion[2], STEP_HEIGHT,
                      self.on_ground, self.sneaking)
        result.stop_clipped(motion)
        self.on_ground = result.on_ground
        self._fall(result.fall_dy)
        motion[1] = (motion[1] - GRAVITY) * VERTICAL_DRAG
        motion[0] *= friction
        motion[2] *= friction
        self.time_alive += 1
        if self.on_ground and not self.sneaking:
            dx, dz = self.x - x0, self.z - z0
            self.walked_cm += int(sqrt(dx * dx + dz * dz) * 100.0 + 0.5)

    def _accelerate(self, strafe: float, forward: float, acceleration: float) -> None:
        """``Entity.moveRelative``: input turned by yaw, normalised only when longer than 1."""
        length = strafe * strafe + forward * forward
        if length < 1e-4:
            return
        length = max(sqrt(length), 1.0)
        strafe *= acceleration / length
        forward *= acceleration / length
        rad = self.yaw * 0.017453292
        sin, cos = math.sin(rad), math.cos(rad)
        self.motion[0] += strafe * cos - forward * sin
        self.motion[2] += forward * cos + strafe * sin

    def _fall(self, dy: float) -> None:
        """``updateFallState`` + ``EntityPlayer.fall``: a landing after >= 2 blocks counts as
        fallen distance (part of DistanceTravelled)."""
        if self.on_ground:
            if self.fall_distance >= 2.0:
                self.fallen_cm += int(self.fall_distance * 100.0 + 0.5)
            self.fall_distance = 0.0
        elif dy < 0.0:
            self.fall_distance -= dy

    @property
    def distance_travelled_cm(self) -> int:
        return self.walked_cm + self.fallen_cm

    # -- discrete and absolute moves ----------------------------------------------------------------
    def move_discrete(self, world: VoxelWorld, dx: int, dy: int, dz: int) -> None:
        """DiscreteMovementCommands: ``player.move`` by whole blocks; an off-centre result is undone."""
        x0, z0 = self.x, self.z
        was_on_ground = self.on_ground
        self.on_ground = move(world, self.box, float(dx), float(dy), float(dz), STEP_HEIGHT,
                              self.on_ground).on_ground
        fx, fz = self.x - floor(self.x), self.z - floor(self.z)
        if abs(fx - 0.5) + abs(fz - 0.5) > 0.01:
            move(world, self.box, x0 - self.x, 0.0, z0 - self.z, STEP_HEIGHT, self.on_ground)
        elif was_on_ground:
            ddx, ddz = self.x - x0, self.z - z0
            self.walked_cm += int(sqrt(ddx * ddx + ddz * ddz) * 100.0 + 0.5)

    def fall_to_ground(self, world: VoxelWorld) -> None:
        """DiscreteMovementCommands ``autoFall``: drop block by block until standing (at most 256)."""
        for _ in range(256):
            if self.on_ground:
                return
            self.on_ground = move(world, self.box, 0.0, floor(self.y - 1e-7) - self.y, 0.0).on_ground

    def teleport(self, world: VoxelWorld, x: float | None = None, y: float | None = None,
                 z: float | None = None) -> None:
        """AbsoluteMovementCommands: set the axes given; motion along those axes stops."""
        nx, ny, nz = self.x, self.y, self.z
        if x is not None:
            nx, self.motion[0] = x, 0.0
        if y is not None:
            ny, self.motion[1] = y, 0.0
        if z is not None:
            nz, self.motion[2] = z, 0.0
        self.set_position(nx, ny, nz)
        self.on_ground = False
        self.fall_distance = 0.0
        self.settle(world)
