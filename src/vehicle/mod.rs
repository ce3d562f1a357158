//! Vehicles and trains: axle layouts, Eurocode HSLM-A trains.

pub mod hslm;
pub mod modal;
pub mod multibody;
pub mod params;
pub mod train;

pub use train::{Axle, AxleLayout, TrainSpec};
