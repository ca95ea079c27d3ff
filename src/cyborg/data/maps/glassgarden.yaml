# map_server map written by cyborg from glassgarden.map
image: glassgarden.pgm
mode: trinary
resolution: 0.1
origin: [-19.0, -3.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
