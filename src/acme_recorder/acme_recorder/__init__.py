"""Job recordings of the ACME graph: rosbag2 directories with MCAP storage."""
