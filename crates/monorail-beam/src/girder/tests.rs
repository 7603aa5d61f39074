//! Unit tests of the girder.
