//! Vehicles and trains: axle layouts, Eurocode HSLM-A trains.

pub mod hslm;
