//! Mechanics of pushing: the COR locus of a disk (Peshkin & Sanderson 1985), support
//! distributions and their energy-minimizing COR.
