seed: 7
water:
  preset: lake
