mod adaptive;
mod bounce;
mod closed_form;
mod mclachlan;
mod paper_law;
mod rk4;
mod sleigh;
mod vakonomic;
