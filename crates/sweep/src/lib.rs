//! colony-sweep (skeleton; owner fills in).
