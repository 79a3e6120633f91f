description: The pushing domain, the red block, the wall and the target (wall task)
plugin: push_wall
