mod bodies_csv;
mod bodies_table;
mod rrd;
mod rrd_bodies;
mod rrd_sleigh;
mod rrd_view;
mod sleigh;
