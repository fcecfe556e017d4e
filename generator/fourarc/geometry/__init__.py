"""Pure geometry: the four-arc cam, tooth layout, tooth forms, kinematics, a whole design."""
