//! colony-sim (skeleton; owner fills in).
