"""Hand-eye calibration: a drop-in for cv2.calibrateHandEye, and the whole handeye toolkit from numpy.

`a_T_b` maps points in frame b into frame a. A robot pose is `base_T_gripper`, a sensor observation
`sensor_T_target`. Eye-in-hand, X = `gripper_T_sensor`; eye-to-hand, X = `base_T_sensor`.
"""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str
METHODS: Tuple[str, ...]

Path = Union[str, "PathLike[str]"]
Method = Union[str, int, None]

class HandEyeError(ValueError):
    """Anything handeye refuses."""

class DegenerateMotionError(HandEyeError):
    """The motions do not determine X (parallel rotation axes, no rotation, too few stations)."""

class InputError(HandEyeError):
    """Bad input: an unreadable file (`file`, `line`) or an unusable array (both None)."""

    file: Optional[str]
    line: Optional[int]

class PictureError(HandEyeError):
    """Pictures that give no calibration: too few show the board, or a picture is unusable."""

class Result:
    """One calibration; `to_json()` is `handeye solve --format json` on the same data."""

    @property
    def X(self) -> NDArray[np.float64]:
        """X, 4×4: `gripper_T_sensor` eye-in-hand, `base_T_sensor` eye-to-hand."""
    @property
    def target(self) -> NDArray[np.float64]:
        """The other constant, 4×4: `base_T_target` eye-in-hand, `gripper_T_target` eye-to-hand."""
    @property
    def uncertainty(self) -> Optional[Dict[str, Any]]:
        """`translation_mm_1sigma`, `rotation_deg_1sigma`, `covariance` (6×6); None for closed forms."""
    @property
    def outliers(self) -> List[Dict[str, Any]]: ...
    @property
    def residuals(self) -> Dict[str, Any]: ...
    @property
    def diagnostics(self) -> Dict[str, Any]: ...
    @property
    def noise(self) -> Optional[Dict[str, Any]]: ...
    @property
    def method(self) -> str: ...
    @property
    def prediction(self) -> Optional[Dict[str, Any]]: ...
    @property
    def cross_validation(self) -> Optional[Dict[str, Any]]: ...
    @property
    def constraints(self) -> List[Dict[str, Any]]: ...
    @property
    def motion_class(self) -> Dict[str, Any]: ...
    def predict(self, points: ArrayLike, base_T_gripper: Optional[ArrayLike] = None) -> List[Dict[str, Any]]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...

class Check:
    """A diagnosis; `to_json()` is `handeye check --format json` on the same data."""

    @property
    def verdict(self) -> str: ...
    @property
    def findings(self) -> List[Dict[str, Any]]: ...
    @property
    def next_motion(self) -> Optional[Dict[str, Any]]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...

def calibrate_hand_eye(
    R_gripper2base: ArrayLike,
    t_gripper2base: ArrayLike,
    R_target2cam: ArrayLike,
    t_target2cam: ArrayLike,
    method: Method = None,
    *,
    allow_undetermined: bool = False,
) -> Tuple[NDArray[np.float64], NDArray[np.float64]]:
    """cv2.calibrateHandEye: returns (R_cam2gripper 3×3, t_cam2gripper 3×1). Default method `ml`."""

def calibrate_robot_world_hand_eye(
    R_world2cam: ArrayLike,
    t_world2cam: ArrayLike,
    R_base2gripper: ArrayLike,
    t_base2gripper: ArrayLike,
    method: Method = None,
    *,
    allow_undetermined: bool = False,
) -> Tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """cv2.calibrateRobotWorldHandEye: returns (R_base2world, t_base2world, R_gripper2cam, t_gripper2cam)."""

def solve(
    robot_poses: Union[ArrayLike, Path],
    sensor_poses: Optional[ArrayLike] = None,
    *,
    setup: str = "eye-in-hand",
    method: str = "ml",
    rot_noise_deg: Optional[float] = None,
    trans_noise_mm: Optional[float] = None,
    robot_rot_noise_deg: Optional[float] = None,
    robot_trans_noise_mm: Optional[float] = None,
    min_rotation_deg: float = 1.0,
    robot_format: str = "quaternion",
    robot_rotation: str = "quaternion",
    sensor_rotation: str = "quaternion",
    units: str = "m",
    angles: str = "rad",
    sensor_file: Optional[Path] = None,
    join: str = "row",
    target: Optional[str] = None,
    camera: Optional[Path] = None,
    calibrate_camera: bool = False,
    refine_camera: bool = False,
    pixel_noise: Optional[float] = None,
    fix_aspect: bool = False,
    no_tangential: bool = False,
    no_k3: bool = False,
    max_rot_sigma_deg: float = 2.0,
    max_trans_sigma_mm: float = 25.0,
    allow_undetermined: bool = False,
    robot_joints: Optional["Kinematics"] = None,
    subpix_window: Optional[int] = None,
    robot_units: Optional[str] = None,
    sensor_units: Optional[str] = None,
    robot_model: Optional[str] = None,
    columns: Optional[Dict[str, str]] = None,
    images: Optional[Path] = None,
    at: Optional[ArrayLike] = None,
    target_height: Optional[float] = None,
    sensor_offset: Optional[float] = None,
    target_position: Optional[Sequence[float]] = None,
    sensor_position: Optional[Sequence[float]] = None,
    known_sigma_mm: Optional[float] = None,
) -> Result:
    """Finds X from (N, 4, 4) `base_T_gripper` and `sensor_T_target`, a station file, or pictures.
    An `ml` answer with a 1σ over the limits raises DegenerateMotionError unless allow_undetermined.
    A SCARA's or a gantry's run needs one known value (target_height, sensor_offset,
    target_position or sensor_position, metres) or allow_undetermined."""

def read_stations(
    path: Path,
    *,
    robot_format: str = "quaternion",
    robot_rotation: str = "quaternion",
    sensor_rotation: str = "quaternion",
    units: str = "m",
    angles: str = "rad",
    sensor_file: Optional[Path] = None,
    join: str = "row",
    robot_joints: Optional["Kinematics"] = None,
    robot_units: Optional[str] = None,
    sensor_units: Optional[str] = None,
    robot_model: Optional[str] = None,
    columns: Optional[Dict[str, str]] = None,
) -> Tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The (N, 4, 4) robot and sensor poses of a station file, through the command line's readers."""

def check(
    robot_poses: Union[ArrayLike, Path],
    sensor_poses: Optional[ArrayLike] = None,
    *,
    setup: str = "eye-in-hand",
    robot_format: str = "quaternion",
    robot_rotation: str = "quaternion",
    sensor_rotation: str = "quaternion",
    units: str = "m",
    angles: str = "rad",
    sensor_file: Optional[Path] = None,
    join: str = "row",
    robot_joints: Optional["Kinematics"] = None,
    robot_units: Optional[str] = None,
    sensor_units: Optional[str] = None,
    robot_model: Optional[str] = None,
    columns: Optional[Dict[str, str]] = None,
) -> Check:
    """Diagnoses a recording, as `handeye check` does."""

def simulate(
    stations: int,
    *,
    setup: str = "eye-in-hand",
    seed: int = 1,
    rot_noise_deg: float = 0.0,
    trans_noise_mm: float = 0.0,
    robot_rot_noise_deg: float = 0.0,
    robot_trans_noise_mm: float = 0.0,
    outliers: float = 0.0,
    robot: str = "arm",
    tilt_deg: float = 0.0,
) -> Tuple[NDArray[np.float64], NDArray[np.float64], Dict[str, Any]]:
    """A simulated run: (robot_poses, sensor_poses, truth); robot "arm", "scara" or "gantry"."""

def detect(
    stations: Path,
    *,
    target: str,
    camera: Path,
    robot_format: str = "quaternion",
    robot_rotation: str = "quaternion",
    units: str = "m",
    angles: str = "rad",
    robot_joints: Optional["Kinematics"] = None,
    subpix_window: Optional[int] = None,
    robot_units: Optional[str] = None,
    sensor_units: Optional[str] = None,
    robot_model: Optional[str] = None,
    columns: Optional[Dict[str, str]] = None,
    images: Optional[Path] = None,
) -> List[Dict[str, Any]]:
    """The board in every station's picture: ids, pixels and `sensor_T_target` per station."""

def calibrate_camera(
    images: Sequence[Path],
    *,
    target: str,
    fix_aspect: bool = False,
    no_tangential: bool = False,
    no_k3: bool = False,
    subpix_window: Optional[int] = None,
) -> Dict[str, Any]:
    """A camera's intrinsics from pictures of the board: `camera_matrix`, `dist_coeffs`, `rms`, …"""

class Kinematics:
    """A robot's forward kinematics: a URDF or DH-table (YAML) file, or robot_model= one of ur3e,
    ur5e, ur10e, ur16e (base to tool0) or panda (panda_link0 to panda_link8). `tool`, a 4×4
    tip_T_tool in metres, is appended to the tip. Pass as robot_joints= to read joint columns."""
    def __init__(
        self,
        path: Optional[Path] = None,
        *,
        robot_model: Optional[str] = None,
        base_link: Optional[str] = None,
        tip_link: Optional[str] = None,
        tool: Optional[ArrayLike] = None,
    ) -> None: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def base_frame(self) -> str: ...
    @property
    def tip_frame(self) -> str: ...
    def forward(self, joints: ArrayLike, angles: str = "rad", units: str = "m") -> NDArray[np.float64]:
        """base_T_tip: (N, 4, 4) for (N, joints) values, a 4×4 for one vector."""
    def inverse(
        self, poses: ArrayLike, seed: Optional[Sequence[float]] = None, angles: str = "rad", units: str = "m"
    ) -> NDArray[np.float64]:
        """Joint values putting the tip at `poses` (a 4×4 or (N, 4, 4)): (n,) or (N, n), each the
        solution nearest the one before (the first nearest `seed`). Out of reach: InputError."""

def forward_kinematics(
    joints: ArrayLike,
    kinematics: Optional[Path] = None,
    *,
    robot_model: Optional[str] = None,
    base_link: Optional[str] = None,
    tip_link: Optional[str] = None,
    tool: Optional[ArrayLike] = None,
    angles: str = "rad",
    units: str = "m",
) -> NDArray[np.float64]:
    """base_T_tip from joint values, as `handeye fk` computes it."""

def inverse_kinematics(
    poses: ArrayLike,
    kinematics: Optional[Path] = None,
    *,
    robot_model: Optional[str] = None,
    base_link: Optional[str] = None,
    tip_link: Optional[str] = None,
    tool: Optional[ArrayLike] = None,
    seed: Optional[Sequence[float]] = None,
    angles: str = "rad",
    units: str = "m",
) -> NDArray[np.float64]:
    """Joint values from robot poses, as `handeye ik` computes them."""

def plan(
    robot_model: Optional[str] = None,
    kinematics: Optional[Path] = None,
    *,
    setup: str = "eye-in-hand",
    stations: Optional[int] = None,
    until_mm: Optional[float] = None,
    recorded: Optional[Path] = None,
    target: str = "chessboard:9x6:0.025",
    camera: Optional[Path] = None,
    fov_deg: Optional[float] = None,
    resolution: Optional[str] = None,
    x: Optional[ArrayLike] = None,
    board_pose: Optional[ArrayLike] = None,
    start_joints_deg: Optional[Sequence[float]] = None,
    max_tilt_deg: Optional[float] = None,
    min_square_px: Optional[float] = None,
    margin_px: Optional[float] = None,
    pixel_noise: Optional[float] = None,
    robot_rot_noise_deg: Optional[float] = None,
    robot_trans_noise_mm: Optional[float] = None,
    floor_z: Optional[float] = None,
    keep_out: Optional[Sequence[float]] = None,
    at: Optional[Sequence[float]] = None,
    seed: Optional[int] = None,
) -> Dict[str, Any]:
    """A recording plan, as `handeye plan --format json` reports it, with `joints` (N, n),
    `base_T_gripper` (N, 4, 4), `stations_csv` and `urscript` (None for other than six joints)."""

def read_bag(
    recording: Optional[Path] = None,
    *,
    base_frame: Optional[str] = None,
    gripper_frame: Optional[str] = None,
    image_topic: Optional[str] = None,
    camera_info_topic: Optional[str] = None,
    target: Optional[str] = None,
    camera: Optional[Path] = None,
    sensor_frame: Optional[str] = None,
    tracked_frame: Optional[str] = None,
    joint_states: Optional[str] = None,
    kinematics: Optional[Path] = None,
    robot_model: Optional[str] = None,
    robot_pose_topic: Optional[str] = None,
    sensor_pose_topic: Optional[str] = None,
    robot_stream: Optional[Path] = None,
    sensor_stream: Optional[Path] = None,
    setup: str = "eye-in-hand",
    time_offset: Optional[float] = None,
    max_time_offset: Optional[float] = None,
    all_frames: bool = False,
    still_mm_s: Optional[float] = None,
    still_deg_s: Optional[float] = None,
    still_window_ms: Optional[float] = None,
    out_dir: Optional[Path] = None,
    force: bool = False,
) -> Dict[str, Any]:
    """Stations from a ROS bag (MCAP, sqlite3, ROS 1) or two timestamped CSV streams, as `handeye bag`:
    `report` (its `--format json`), `base_T_gripper` (N, 4, 4), `sensor_T_target` (N, 4, 4) or None
    for pictures, `pictures` (list of (H, W) uint8) or None, `camera`, `stamps_s` (N,), and
    `stations_file`/`camera_file` with `out_dir=`."""

def list_bag(recording: Path) -> Dict[str, Any]:
    """What a ROS bag holds, as `handeye bag --list --format json`: `format`, `files`, `span_s`,
    `topics` (`name`, `type`, `messages`, `rate_hz`), `tf` (`parent`, `child`, `static`,
    `samples`, `span_s`) and `damage`."""

def compare(
    a: Union[Result, Path],
    b: Union[Result, Path],
    *,
    at: Optional[ArrayLike] = None,
    max_sigma: float = 3.0,
) -> Dict[str, Any]:
    """How far two calibrations differ, in σ of both, at working points."""
