// What the subcommands share, by concern: the command line (args.hpp),
// progress and batch reports (progress.hpp), models and classifier options
// (model_options.hpp), and what a command reads (inputs.hpp).
#pragma once

#include "args.hpp"
#include "inputs.hpp"
#include "model_options.hpp"
#include "progress.hpp"
