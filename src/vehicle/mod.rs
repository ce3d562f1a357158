//! Vehicles and trains: axle layouts, Eurocode HSLM-A trains.

pub mod hslm;
pub mod train;

pub use train::{Axle, AxleLayout, TrainSpec};
