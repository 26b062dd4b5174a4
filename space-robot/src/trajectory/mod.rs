//! The trajectory CSV of model.md §10: written whole or not at all ([`Trajectory`]), and any
//! tool's trajectory read back one sample at a time ([`SampleReader`]).

mod read;
mod write;
mod write_parts;

pub use read::{
    ANGLE_LIMIT, LineCapped, MAX_LINE_BYTES, OptionalObstacleColumns, POSITION_LIMIT, RATE_LIMIT, ReadOptions, Sample, SampleReader,
    TIME_LIMIT, VELOCITY_COLUMNS, velocity_columns,
};
pub use write::{ObstacleColumns, Row, Trajectory, header};
