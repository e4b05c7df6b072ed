//! Where everything in the yard stands at the start: rows of vehicles, each row under a band
//! of boxes in a grid, and four walls round them. Plain numbers (f64); the world is built from
//! them in [`super::world`].

/// One body's start: its centre and heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Place {
    /// The centre of mass.
    pub position: [f64; 2],
    /// The heading (the body's x axis), in radians.
    pub angle: f64,
}

/// One vehicle's start: the tractor and, behind it on the hitch, the trailer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VehicleStart {
    /// The tractor (the roller racer's front body).
    pub tractor: Place,
    /// The trailer (its rear body), straight behind the tractor.
    pub trailer: Place,
}

/// A fixed wall: a cuboid's centre and half extents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallBlock {
    /// The centre.
    pub center: [f64; 2],
    /// Half the width and half the height.
    pub half: [f64; 2],
}

/// The bodies of the roller racer (`comparisons/roller-racer.toml`): masses, inertias, the
/// hitch's anchors; with cuboids that leave a gap between tractor and trailer when straight.
pub mod vehicle {
    /// The tractor's mass and inertia about its centre.
    pub const TRACTOR: (f64, f64) = (1.0, 0.1);
    /// The trailer's mass and inertia about its centre.
    pub const TRAILER: (f64, f64) = (0.5, 0.04);
    /// The hitch: on the tractor, behind its centre; on the trailer, ahead of its centre.
    pub const HITCH: ([f64; 2], [f64; 2]) = ([-0.4, 0.0], [0.3, 0.0]);
    /// The tractor's cuboid, half extents.
    pub const TRACTOR_HALF: [f64; 2] = [0.3, 0.15];
    /// The trailer's cuboid, half extents.
    pub const TRAILER_HALF: [f64; 2] = [0.22, 0.12];
    /// The distance from the tractor's centre to the trailer's when the hitch is straight.
    pub const LENGTH: f64 = 0.7;
}

/// A box's half side.
pub const BOX_HALF: f64 = 0.15;
/// The boxes' grid pitch.
pub const BOX_PITCH: f64 = 0.8;
/// The distance between two vehicles of a row, and between two rows.
pub const CELL: f64 = 4.0;
/// Boxes per vehicle: a band of two rows of five per cell above each vehicle's row.
pub const BOXES_PER_VEHICLE: usize = 10;
/// The heading of the vehicles at the start: up into their band in even rows, down in odd.
pub const HEADING: f64 = 0.35;
/// The walls' thickness, and the clearance between them and the grid.
const WALL: (f64, f64) = (1.0, 1.0);

/// The whole yard at the start.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// The vehicles, row by row.
    pub vehicles: Vec<VehicleStart>,
    /// The boxes' centres (each box upright).
    pub boxes: Vec<[f64; 2]>,
    /// The four walls.
    pub walls: [WallBlock; 4],
}

impl Layout {
    /// `rows` rows of `per_row` vehicles, [`CELL`] apart, each row with its band of
    /// [`BOXES_PER_VEHICLE`] boxes per vehicle; none of them overlaps another.
    pub fn new(rows: usize, per_row: usize) -> Self {
        let mut vehicles = Vec::with_capacity(rows * per_row);
        let mut boxes = Vec::with_capacity(rows * per_row * BOXES_PER_VEHICLE);
        for row in 0..rows {
            let y = row as f64 * CELL;
            let heading = if row % 2 == 0 { HEADING } else { -HEADING };
            for i in 0..per_row {
                let x = i as f64 * CELL + 0.5 * CELL;
                vehicles.push(vehicle_at([x, y + 1.0], heading));
            }
            let per_box_row = per_row * BOXES_PER_VEHICLE / 2;
            for k in 0..2 {
                for i in 0..per_box_row {
                    let x = (i as f64 + 0.5) * BOX_PITCH;
                    boxes.push([x, y + 2.6 + k as f64 * BOX_PITCH]);
                }
            }
        }
        let size = [per_row as f64 * CELL, rows as f64 * CELL];
        Self {
            vehicles,
            boxes,
            walls: walls(size),
        }
    }
}

/// A vehicle with its tractor at `at`, heading `angle`, the trailer straight behind.
fn vehicle_at(at: [f64; 2], angle: f64) -> VehicleStart {
    let (s, c) = angle.sin_cos();
    let behind = [at[0] - vehicle::LENGTH * c, at[1] - vehicle::LENGTH * s];
    VehicleStart {
        tractor: Place {
            position: at,
            angle,
        },
        trailer: Place {
            position: behind,
            angle,
        },
    }
}

/// Four walls round the grid of `size` (from the origin), [`WALL`]'s clearance away.
fn walls(size: [f64; 2]) -> [WallBlock; 4] {
    let (thick, gap) = WALL;
    let (w, h) = (size[0], size[1]);
    let half = 0.5 * thick;
    let (long_x, long_y) = (0.5 * w + gap + thick, 0.5 * h + gap + thick);
    let (cx, cy) = (0.5 * w, 0.5 * h);
    [
        WallBlock {
            center: [cx, -gap - half],
            half: [long_x, half],
        },
        WallBlock {
            center: [cx, h + gap + half],
            half: [long_x, half],
        },
        WallBlock {
            center: [-gap - half, cy],
            half: [half, long_y],
        },
        WallBlock {
            center: [w + gap + half, cy],
            half: [half, long_y],
        },
    ]
}
