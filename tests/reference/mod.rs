mod adaptive;
mod closed_form;
mod paper_law;
mod rk4;
mod vakonomic;
