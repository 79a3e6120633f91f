description: Kinematic playback of the planned joint path (traces frames, point-body contacts, no dynamics)
plugin: kinematic
