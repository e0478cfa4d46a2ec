// Every differentiable op of the engine.
#pragma once

#include "core/autograd/engine.h"
#include "core/autograd/grad_mode.h"
#include "core/ops/activation.h"
#include "core/ops/broadcast.h"
#include "core/ops/conv1d.h"
#include "core/ops/dropout.h"
#include "core/ops/elementwise.h"
#include "core/ops/loss.h"
#include "core/ops/matmul.h"
#include "core/ops/normalization.h"
#include "core/ops/pooling.h"
#include "core/ops/reduction.h"
#include "core/ops/shape_ops.h"
#include "core/tensor/tensor.h"
