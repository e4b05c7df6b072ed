mod bodies_csv;
mod rrd;
mod rrd_bodies;
mod rrd_sleigh;
mod rrd_view;
mod sleigh;
