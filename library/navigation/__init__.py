"""Navigation (book ch. 7): global planners, local planning, basic abilities and path control."""
