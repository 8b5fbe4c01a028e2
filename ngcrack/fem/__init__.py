"""The finite-element machinery: meshes of the specimens, the one assembly of the coupled problem, the direct and
Newton solves, sampling."""
