# tools/jointsim: (being written)
