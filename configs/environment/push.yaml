description: The pushing domain, six blocks on the table (circle and line tasks)
plugin: push
