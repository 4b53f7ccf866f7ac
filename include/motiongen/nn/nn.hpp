// Everything of motiongen::nn in one include (the learning core: layers, LTI, models, training).
#pragma once

#include "motiongen/nn/activation.hpp"
#include "motiongen/nn/checkpoint.hpp"
#include "motiongen/nn/compose.hpp"
#include "motiongen/nn/free_vector.hpp"
#include "motiongen/nn/layer.hpp"
#include "motiongen/nn/linear.hpp"
#include "motiongen/nn/loss.hpp"
#include "motiongen/nn/lti.hpp"
#include "motiongen/nn/models.hpp"
#include "motiongen/nn/network.hpp"
#include "motiongen/nn/optimizer.hpp"
#include "motiongen/nn/recurrent.hpp"
#include "motiongen/nn/schedule.hpp"
#include "motiongen/nn/serialize.hpp"
#include "motiongen/nn/standardize.hpp"
#include "motiongen/nn/training.hpp"
