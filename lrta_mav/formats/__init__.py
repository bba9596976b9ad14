"""Mission file formats: QGC WPL 110 ``.waypoints``, QGroundControl ``.plan``, GeoJSON, KML."""
