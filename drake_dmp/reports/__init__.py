"""Reports of runs: the thesis's figures, Meshcat HTML replays, block-diagram export."""
