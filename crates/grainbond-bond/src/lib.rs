//! grainbond-bond (under construction).
