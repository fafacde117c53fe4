vote_cell_px: 15
