//! colony-gsd (skeleton; owner fills in).
