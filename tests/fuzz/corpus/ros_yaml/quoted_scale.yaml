mode: "scale"
image: "a b.png"
resolution: 0.05
origin: [-1.5, 2.0, 0.7]
negate: 1
occupied_thresh: 0.65
free_thresh: 0.196
