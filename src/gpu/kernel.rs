/// How a pass sees one of its buffers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Binding {
    Uniform,
    StorageRead,
    StorageReadWrite,
    /// A 2D rgba32float texture read with textureLoad.
    Texture,
    /// A 2D rgba32float storage texture written with textureStore.
    StorageTextureWrite,
}

/// What a binding slot is bound to.
#[derive(Clone, Copy)]
pub enum Resource<'a> {
    Buffer(&'a wgpu::Buffer),
    View(&'a wgpu::TextureView),
}

/// `source` parsed and validated by naga, and the bindings its entry point `main` uses, each
/// with its number and how the shader declares it: a pass's layout is its shader's, so no Rust
/// list repeats what the composer put in. The module goes to wgpu as it is, so the WGSL is
/// parsed once.
pub fn reflect(source: &str) -> std::result::Result<(naga::Module, Vec<(u32, Binding)>), String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))?;
    let entry = module
        .entry_points
        .iter()
        .position(|e| e.name == "main")
        .ok_or("no entry point `main`")?;
    let uses = info.get_entry_point(entry);
    let mut bindings = Vec::new();
    for (handle, global) in module.global_variables.iter() {
        let Some(binding) = &global.binding else {
            continue;
        };
        if uses[handle].is_empty() {
            continue;
        }
        if binding.group != 0 {
            return Err(format!(
                "binding {} is in group {}, not 0",
                binding.binding, binding.group
            ));
        }
        let kind = match (global.space, &module.types[global.ty].inner) {
            (naga::AddressSpace::Uniform, _) => Binding::Uniform,
            (naga::AddressSpace::Storage { access }, _) => {
                if access.contains(naga::StorageAccess::STORE) {
                    Binding::StorageReadWrite
                } else {
                    Binding::StorageRead
                }
            }
            (
                naga::AddressSpace::Handle,
                naga::TypeInner::Image {
                    class: naga::ImageClass::Storage { .. },
                    ..
                },
            ) => Binding::StorageTextureWrite,
            (naga::AddressSpace::Handle, naga::TypeInner::Image { .. }) => Binding::Texture,
            (space, _) => {
                return Err(format!(
                    "binding {} is in address space {space:?}",
                    binding.binding
                ))
            }
        };
        bindings.push((binding.binding, kind));
    }
    bindings.sort_by_key(|&(number, _)| number);
    Ok((module, bindings))
}

/// A compute pipeline and its bind-group layout: code only, no buffers.
pub struct Kernel {
    pub pipeline: wgpu::ComputePipeline,
    pub layout: wgpu::BindGroupLayout,
    pub label: &'static str,
}

/// Workgroup size of every per-particle pass; must match `WORKGROUP_SIZE` in common.wgsl.
pub const WORKGROUP_SIZE: u32 = 64;

fn binding_type(b: Binding) -> wgpu::BindingType {
    let buffer = |ty| wgpu::BindingType::Buffer {
        ty,
        has_dynamic_offset: false,
        min_binding_size: None,
    };
    match b {
        Binding::Uniform => buffer(wgpu::BufferBindingType::Uniform),
        Binding::StorageRead => buffer(wgpu::BufferBindingType::Storage { read_only: true }),
        Binding::StorageReadWrite => buffer(wgpu::BufferBindingType::Storage { read_only: false }),
        Binding::Texture => wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        Binding::StorageTextureWrite => wgpu::BindingType::StorageTexture {
            access: wgpu::StorageTextureAccess::WriteOnly,
            format: wgpu::TextureFormat::Rgba32Float,
            view_dimension: wgpu::TextureViewDimension::D2,
        },
    }
}

impl Kernel {
    /// Compiles `source` with entry point `main`, specialised by pipeline-overridable
    /// `constants`, with each binding at its number.
    fn from_shader(
        device: &wgpu::Device,
        label: &'static str,
        source: wgpu::ShaderSource<'_>,
        bindings: &[(u32, Binding)],
        constants: &[(&str, f64)],
    ) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source,
        });
        let entries: Vec<wgpu::BindGroupLayoutEntry> = bindings
            .iter()
            .map(|&(slot, b)| wgpu::BindGroupLayoutEntry {
                binding: slot,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: binding_type(b),
                count: None,
            })
            .collect();
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some(label),
            entries: &entries,
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(label),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some("main"),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants,
                zero_initialize_workgroup_memory: true,
            },
            cache: None,
        });
        Self {
            pipeline,
            layout,
            label,
        }
    }

    /// A bind group with each buffer and texture view at its slot.
    pub fn bind_with_views(
        &self,
        device: &wgpu::Device,
        buffers: &[(u32, &wgpu::Buffer)],
        views: &[(u32, &wgpu::TextureView)],
    ) -> wgpu::BindGroup {
        let mut entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .map(|&(slot, b)| wgpu::BindGroupEntry {
                binding: slot,
                resource: b.as_entire_binding(),
            })
            .collect();
        entries.extend(views.iter().map(|&(slot, v)| wgpu::BindGroupEntry {
            binding: slot,
            resource: wgpu::BindingResource::TextureView(v),
        }));
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(self.label),
            layout: &self.layout,
            entries: &entries,
        })
    }

    /// Records one dispatch of this kernel over `invocations` threads of `workgroup_size`.
    pub fn dispatch(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        bind_group: &wgpu::BindGroup,
        invocations: u32,
        workgroup_size: u32,
    ) {
        let (x, y) = dispatch_size(invocations, workgroup_size);
        let mut pass = crate::gpu::profile::compute_pass(encoder, self.label);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.dispatch_workgroups(x, y, 1);
    }
}

/// One pass's kernel tied to its buffers: what each pass module holds.
pub struct BoundKernel {
    pub kernel: Kernel,
    pub bind_group: wgpu::BindGroup,
    /// The binding numbers it binds.
    bindings: Vec<u32>,
}

impl BoundKernel {
    /// Compiles `source` and binds each binding its `main` uses (read from the WGSL) to what
    /// `resources` gives its slot: the pass lists no bindings. An error names a slot the shader
    /// uses that `resources` does not have.
    pub fn reflected<'r, S: Copy + std::fmt::Debug>(
        device: &wgpu::Device,
        label: &'static str,
        source: &str,
        slot_of: impl Fn(u32) -> Option<S>,
        resources: impl Fn(S) -> Option<Resource<'r>>,
        constants: &[(&str, f64)],
    ) -> std::result::Result<Self, String> {
        let (module, bindings) = reflect(source).map_err(|e| format!("{label}: {e}"))?;
        let mut layout = Vec::with_capacity(bindings.len());
        let mut buffers = Vec::new();
        let mut views = Vec::new();
        for (number, kind) in bindings {
            let slot =
                slot_of(number).ok_or_else(|| format!("{label}: binding {number} is no slot"))?;
            match resources(slot) {
                Some(Resource::Buffer(buffer)) => buffers.push((number, buffer)),
                Some(Resource::View(view)) => views.push((number, view)),
                None => {
                    return Err(format!(
                        "{label} binds {slot:?}, which this scene's data lacks"
                    ))
                }
            }
            layout.push((number, kind));
        }
        let source = wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(module));
        let kernel = Kernel::from_shader(device, label, source, &layout, constants);
        let bind_group = kernel.bind_with_views(device, &buffers, &views);
        let bindings = layout.iter().map(|&(number, _)| number).collect();
        Ok(Self {
            kernel,
            bind_group,
            bindings,
        })
    }

    /// Whether it binds binding number `number`.
    pub fn binds(&self, number: u32) -> bool {
        self.bindings.contains(&number)
    }

    /// One dispatch over `invocations` threads in workgroups of `WORKGROUP_SIZE`.
    pub fn dispatch(&self, encoder: &mut wgpu::CommandEncoder, invocations: u32) {
        self.kernel
            .dispatch(encoder, &self.bind_group, invocations, WORKGROUP_SIZE);
    }

    /// One dispatch of `groups` workgroups inside an open compute pass (wgpu orders the
    /// dispatches of a pass as it does separate passes).
    pub fn dispatch_in(&self, pass: &mut wgpu::ComputePass<'_>, groups: (u32, u32)) {
        pass.set_pipeline(&self.kernel.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.dispatch_workgroups(groups.0, groups.1, 1);
    }

    /// One dispatch inside an open compute pass whose workgroup counts a GPU pass wrote into
    /// `args` (three u32 at offset 0).
    pub fn dispatch_indirect_in(&self, pass: &mut wgpu::ComputePass<'_>, args: &wgpu::Buffer) {
        self.dispatch_indirect_at_in(pass, args, 0);
    }

    /// As `dispatch_indirect_in`, the three u32 at `offset` bytes into `args`.
    pub fn dispatch_indirect_at_in(
        &self,
        pass: &mut wgpu::ComputePass<'_>,
        args: &wgpu::Buffer,
        offset: u64,
    ) {
        pass.set_pipeline(&self.kernel.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.dispatch_workgroups_indirect(args, offset);
    }
}

/// Workgroup counts (x, y) covering `invocations`, folded into a second dimension past the
/// 65535-per-dimension limit. Shaders recover the linear index with `linear_index` in common.wgsl.
pub fn dispatch_size(invocations: u32, workgroup_size: u32) -> (u32, u32) {
    const MAX_PER_DIM: u32 = 65535;
    let groups = invocations.div_ceil(workgroup_size).max(1);
    if groups <= MAX_PER_DIM {
        (groups, 1)
    } else {
        (MAX_PER_DIM, groups.div_ceil(MAX_PER_DIM))
    }
}
