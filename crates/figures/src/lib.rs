//! colony-figures (being written).
