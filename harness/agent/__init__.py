"""The agent in the game: navigation along A* waypoints, position-feedback control, location search."""
