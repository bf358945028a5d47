//! The visual-servoing laws behind one interface, and their building blocks.

pub mod virtual_cameras;
